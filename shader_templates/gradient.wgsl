// The temporal gradient (A-SVGF, Schied et al. 2018: change detection), for
// ssao.wgsl and ssdo.wgsl with `gradient`: in place of a tile-list entry,
// each invocation takes one stratum (STRATUM × STRATUM texels) and, at its
// centre texel, re-evaluates the previous frame's samples under this
// frame's geometry: the previous frame's subset (the runtime writes it into
// `generic`) at the rotation of the texel where the previous frame saw the
// point (`seed`). Where nothing those samples see moved, that is the
// previous frame's value to rounding; its relative change times the gain is
// λ in [0, 1], and the temporal pass caps the histories around it at 1/λ
// frames. Unlike the reprojection's tests, this sees a changed signal on
// unchanged geometry: the floor beside a moving object.
//#include reproject.wgsl
const STRATUM: u32 = 4u; //#param

@group(0) @binding(13) var<uniform> temporal: TemporalUniforms;
// The occlusion pass's output of the previous frame.
@group(0) @binding(14) var signal_previous: texture_2d<f32>;
// The previous frame's history geometry (temporal.wgsl): length, view distance.
@group(0) @binding(15) var geometry_previous: texture_2d<f32>;
// λ, one texel per stratum.
@group(0) @binding(16) var gradient_out: texture_storage_2d<r32float, write>;
//#if motion
@group(0) @binding(17) var motion_tex: texture_2d<f32>;
//#endif

// The texel where the previous frame saw the surface at `uv` (hardware
// depth `depth`), in xy, with z = 1; z = 0 where it did not see it there (no
// history, off screen, or another view distance: a disocclusion, which the
// temporal pass rejects by itself).
fn previous_texel(uv: vec2<f32>, depth: f32) -> vec3<u32> {
    if (temporal.history_valid == 0u || is_background(frame, depth)) {
        return vec3<u32>(0u);
    }
    let p = world_position(frame, uv, depth);
    let clip = temporal.previous_view_proj * vec4<f32>(p, 1.0);
    let previous_uv = reprojected_uv(uv, clip);
    let texel = floor(previous_uv * frame.compute_size);
    if (!(clip.w > 0.0) || any(texel < vec2<f32>(0.0)) || !all(texel < frame.compute_size)) {
        return vec3<u32>(0u);
    }
    let g = textureSampleLevel(geometry_previous, point_sampler, (texel + 0.5) / frame.compute_size, 0.0);
    if (!(g.x >= 1.0) || !(abs(g.y - clip.w) < temporal.depth_tolerance * clip.w)) {
        return vec3<u32>(0u);
    }
    return vec3<u32>(vec2<u32>(texel), 1u);
}

// Stores λ of stratum `stratum` from the previous frame's value `then` and
// the re-evaluation's `now` (visibility, or luminance).
fn store_gradient(stratum: vec2<u32>, then: f32, now: f32) {
    let change = abs(now - then) / max(max(now, then), 1.0e-3);
    let lambda = clamp(temporal.gradient_gain * change, 0.0, 1.0);
    textureStore(gradient_out, stratum, vec4<f32>(select(0.0, lambda, lambda == lambda), 0.0, 0.0, 1.0));
}

fn luminance(rgb: vec3<f32>) -> f32 {
    return dot(rgb, vec3<f32>(0.2126, 0.7152, 0.0722));
}
