// Joint bilateral upsampling (Kopf et al. 2007) of the reduced-resolution
// result to full resolution, guided by the full-resolution depth and normals
// with the same geometry weights as the bilateral filter. When every
// neighbour is rejected (an isolated pixel) the nearest low-resolution value
// is used, never 0/0.
//#include common.wgsl

//#if generic
//#include generic.wgsl
var<private> KERNEL: i32;
var<private> SCALE: u32;
//#else
const KERNEL: i32 = 3; //#param
const SCALE: u32 = 2u; //#param
//#endif
const TILE_SIZE: u32 = 8u; //#param

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
@group(0) @binding(2) var normal_tex: texture_2d<f32>;
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(4) var signal_in: texture_2d<f32>;
@group(0) @binding(8) var full_depth_tex: texture_2d<f32>;
@group(0) @binding(9) var full_normal_tex: texture_2d<f32>;
//#if ssao
@group(0) @binding(5) var signal_out: texture_storage_2d<r32float, write>;
//#else
@group(0) @binding(5) var signal_out: texture_storage_2d<rgba16float, write>;
@group(0) @binding(6) var bounce_in: texture_2d<f32>;
@group(0) @binding(7) var bounce_out: texture_storage_2d<rgba16float, write>;
//#endif

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    //#if generic
    KERNEL = i32(generic.counts.z);
    SCALE = generic.counts.w;
    //#endif
    let full_size = vec2<i32>(frame.sizes.xy);
    let pixel = vec2<i32>(id.xy);
    if (pixel.x >= full_size.x || pixel.y >= full_size.y) {
        return;
    }
    let full_uv = (vec2<f32>(pixel) + 0.5) / frame.sizes.xy;
    let depth = textureSampleLevel(full_depth_tex, point_sampler, full_uv, 0.0).r;
    if (is_background(frame, depth)) {
        //#if ssao
        textureStore(signal_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 1.0));
        //#else
        textureStore(signal_out, pixel, vec4<f32>(0.0, 0.0, 0.0, 1.0));
        textureStore(bounce_out, pixel, vec4<f32>(0.0));
        //#endif
        return;
    }
    let d0 = view_distance(frame, depth);
    let n0 = decode_normal(textureSampleLevel(full_normal_tex, point_sampler, full_uv, 0.0).xyz);

    let low_size = vec2<i32>(frame.sizes.zw);
    let texel = 1.0 / frame.sizes.zw;
    // Position of this pixel's centre in low-resolution texel units.
    let low = (vec2<f32>(pixel) + 0.5) / f32(SCALE) - 0.5;
    let nearest = clamp(vec2<i32>(floor(low + 0.5)), vec2<i32>(0), low_size - 1);
    let nearest_uv = (vec2<f32>(nearest) + 0.5) * texel;
    let half_kernel = KERNEL / 2;
    let inv_two_sigma2 = 1.0 / (2.0 * 0.5 * 0.5 * f32(half_kernel * half_kernel + 1));

    var sum = vec4<f32>(0.0);
    //#if ssdo
    var bounce_sum = vec4<f32>(0.0);
    //#endif
    var weight_sum = 0.0;
    for (var dy = -half_kernel; dy <= half_kernel; dy++) {
        for (var dx = -half_kernel; dx <= half_kernel; dx++) {
            let q = nearest + vec2<i32>(dx, dy);
            if (q.x < 0 || q.y < 0 || q.x >= low_size.x || q.y >= low_size.y) {
                continue;
            }
            let quv = (vec2<f32>(q) + 0.5) * texel;
            let qd = textureSampleLevel(depth_tex, point_sampler, quv, 0.0).r;
            if (is_background(frame, qd)) {
                continue;
            }
            let qn = decode_normal(textureSampleLevel(normal_tex, point_sampler, quv, 0.0).xyz);
            let offset = vec2<f32>(q) - low;
            let spatial = exp(-dot(offset, offset) * inv_two_sigma2);
            let w = spatial * geometry_weight(frame, d0, n0, view_distance(frame, qd), qn);
            sum += w * textureSampleLevel(signal_in, point_sampler, quv, 0.0);
            //#if ssdo
            bounce_sum += w * textureSampleLevel(bounce_in, point_sampler, quv, 0.0);
            //#endif
            weight_sum += w;
        }
    }
    if (weight_sum > 1.0e-6) {
        textureStore(signal_out, pixel, sum / weight_sum);
        //#if ssdo
        textureStore(bounce_out, pixel, bounce_sum / weight_sum);
        //#endif
    } else {
        textureStore(signal_out, pixel, textureSampleLevel(signal_in, point_sampler, nearest_uv, 0.0));
        //#if ssdo
        textureStore(bounce_out, pixel, textureSampleLevel(bounce_in, point_sampler, nearest_uv, 0.0));
        //#endif
    }
}
