// The viewer's pass to the window for every buffer but the final image: a
// buffer of the frame, mapped to display values (display_common.wgsl).

@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var source: texture_2d<f32>;

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(source));
    let texel = min(vec2<i32>(floor(position.xy / view.texel_size)), size - 1);
    let v = textureLoad(source, texel, 0);
    var c = vec3<f32>(0.0);
    switch view.mode {
        case 0u: {
            c = tonemap(v.rgb, view.exposure);
        }
        case 1u: {
            c = vec3<f32>(clamp(v[view.channel], 0.0, 1.0));
        }
        case 2u: {
            c = clamp(v.rgb * 0.5 + 0.5, vec3<f32>(0.0), vec3<f32>(1.0));
        }
        case 5u: {
            // A mean direction in gba: its unit vector as normals show, grey where it is 0.
            let b = select(vec3<f32>(0.0), normalize(v.gba), dot(v.gba, v.gba) > 1e-12);
            c = clamp(b * 0.5 + 0.5, vec3<f32>(0.0), vec3<f32>(1.0));
        }
        case 6u: {
            // uv now minus uv last frame: grey still, red rightward, green
            // downward, as motion.png (output::motion_colour).
            let m = 0.5 + 0.5 * v.xy * view.motion_scale;
            c = vec3<f32>(select(vec2<f32>(0.5), clamp(m, vec2<f32>(0.0), vec2<f32>(1.0)), abs(m) < vec2<f32>(3.0e38)), 0.5);
        }
        case 3u: {
            if v.r == view.far_depth {
                c = vec3<f32>(1.0);
            } else {
                let d = 1.0 / (view.linearization.x * v.r + view.linearization.y);
                let r = view.distance_range;
                c = vec3<f32>(clamp((d - r.x) / max(r.y - r.x, 1e-12), 0.0, 1.0));
            }
        }
        default: {
            c = vec3<f32>(0.1);
        }
    }
    if view.srgb_target == 1u {
        c = linear(c);
    }
    return vec4<f32>(c, 1.0);
}
