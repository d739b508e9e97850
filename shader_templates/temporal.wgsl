// Temporal accumulation over the Halton period. The occlusion pass takes
// subset `f mod 5` of a set five times its per-frame count (temporal
// variants, see `//#unroll`); this pass reprojects the history (the running
// average of earlier frames) onto this frame's pixels and averages this
// frame's signal into it. A static view reaches the whole set's estimate
// after 5 frames, at the cost of one subset a frame.
//
// The geometry: at a reduced scale (flag `guides`) the downsampling's packed
// guides, at full resolution the depth and normals (surface.wgsl).
//
// The reprojection: this pixel's world position through the previous camera
// (static geometry), or the app's motion vectors (flag `motion`). The history
// is read with bilinear weights over its 2 × 2 texels, each kept only where
// its stored view distance and normal agree with this pixel's; a texel that
// disagrees shows another surface (disocclusion). Where less than a quarter
// of the footprint survives, or the point was off screen or behind the
// previous camera, the average starts afresh; where part of it survives,
// the history counts for that part of its length. Every test is written so that
// NaN rejects. How long a history may grow depends on how far the view of
// the point turned (`view_angle`, below), and with `gradient` on how much
// the signal itself changed there (the temporal gradient, gradient.wgsl).
//
// History texels: signal (and SSDO's bounce) in 32-bit float, so that a long
// running average does not lose its small updates; geometry as (history
// length in frames, view distance, octahedral normal).
//#include common.wgsl
//#include reproject.wgsl
//#include surface.wgsl

const TILE_SIZE: u32 = 8u; //#param
const STRATUM: u32 = 4u; //#param

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
//#if guides
@group(0) @binding(15) var guides_tex: texture_2d<f32>;
//#else
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
@group(0) @binding(2) var normal_tex: texture_2d<f32>;
//#endif
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(4) var signal_in: texture_2d<f32>;
@group(0) @binding(5) var<uniform> temporal: TemporalUniforms;
@group(0) @binding(6) var history_in: texture_2d<f32>;
@group(0) @binding(7) var geometry_in: texture_2d<f32>;
//#if ssao
@group(0) @binding(8) var signal_out: texture_storage_2d<r32float, write>;
//#else
@group(0) @binding(8) var signal_out: texture_storage_2d<rgba32float, write>;
//#endif
@group(0) @binding(9) var geometry_out: texture_storage_2d<rgba32float, write>;
//#if ssdo
@group(0) @binding(10) var bounce_in: texture_2d<f32>;
@group(0) @binding(11) var bounce_history_in: texture_2d<f32>;
@group(0) @binding(12) var bounce_out: texture_storage_2d<rgba32float, write>;
//#endif
//#if motion
// Full resolution, rg: this frame's uv minus the previous frame's (y down).
@group(0) @binding(13) var motion_tex: texture_2d<f32>;
//#endif
//#if gradient
// λ, one texel per stratum (gradient.wgsl).
@group(0) @binding(16) var gradient_tex: texture_2d<f32>;
//#endif

// Octahedral encoding of a unit normal, two values in [-1, 1].
fn encode_octahedral(n: vec3<f32>) -> vec2<f32> {
    let p = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
    if (n.z >= 0.0) {
        return p;
    }
    return (1.0 - abs(p.yx)) * select(vec2<f32>(-1.0), vec2<f32>(1.0), p >= vec2<f32>(0.0));
}

fn decode_octahedral(e: vec2<f32>) -> vec3<f32> {
    let z = 1.0 - abs(e.x) - abs(e.y);
    let t = max(-z, 0.0);
    let xy = e + select(vec2<f32>(t), vec2<f32>(-t), e >= vec2<f32>(0.0));
    return decode_normal(vec3<f32>(xy, z));
}

fn finite(v: vec4<f32>) -> bool {
    return all(abs(v) < vec4<f32>(3.0e38));
}

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.compute_size);
    let pixel = id.xy;
    if (pixel.x >= size.x || pixel.y >= size.y) {
        return;
    }
    let uv = (vec2<f32>(pixel) + 0.5) / frame.compute_size;
    let current = textureSampleLevel(signal_in, point_sampler, uv, 0.0);
    //#if ssdo
    let current_bounce = textureSampleLevel(bounce_in, point_sampler, uv, 0.0);
    //#endif
    let surface = surface_at(uv);
    // A background pixel (no surface, no history) passes its signal through:
    // its history is rejected and its geometry zeroed at the one set of
    // stores at the end. llvmpipe runs both sides of a branch under a mask,
    // so stores of its own here would cost every pixel.
    let background = surface.background;
    let distance = surface.distance;
    let n = surface.normal;
    let p = world_position(frame, uv, surface.depth);

    // Where the surface was in the previous frame, and its view distance then.
    let clip = temporal.previous_view_proj * vec4<f32>(p, 1.0);
    let previous_uv = reprojected_uv(uv, clip);
    let expected = clip.w;

    var history = vec4<f32>(0.0);
    //#if ssdo
    var history_bounce = vec4<f32>(0.0);
    //#endif
    var length = 0.0;
    var weight = 0.0;
    if (temporal.history_valid != 0u && clip.w > 0.0 && !background) {
        // The 2 × 2 texels around the previous position, at 1/256 texel (the
        // sub-texel precision of hardware bilinear filtering), so that an
        // unchanged camera reads its own texel with weight exactly 1.
        let t = round((previous_uv * frame.compute_size - 0.5) * 256.0) / 256.0;
        let base = floor(t);
        let f = t - base;
        for (var k = 0u; k < 4u; k++) {
            let corner = vec2<f32>(f32(k & 1u), f32(k >> 1u));
            let texel = base + corner;
            let w2 = select(1.0 - f, f, corner > vec2<f32>(0.5));
            let w = w2.x * w2.y;
            if (!(w > 0.0) || any(texel < vec2<f32>(0.0)) || !all(texel < frame.compute_size)) {
                continue;
            }
            let tuv = (texel + 0.5) / frame.compute_size;
            let g = textureSampleLevel(geometry_in, point_sampler, tuv, 0.0);
            let same_depth = abs(g.y - expected) < temporal.depth_tolerance * expected;
            let same_normal = dot(decode_octahedral(g.zw), n) > temporal.normal_threshold;
            if (!(g.x >= 1.0) || !same_depth || !same_normal) {
                continue;
            }
            history += w * textureSampleLevel(history_in, point_sampler, tuv, 0.0);
            //#if ssdo
            history_bounce += w * textureSampleLevel(bounce_history_in, point_sampler, tuv, 0.0);
            //#endif
            length += w * g.x;
            weight += w;
        }
    }
    var accepted = !background && weight > 0.25 && finite(history) && length < 3.0e38;
    //#if ssdo
    accepted = accepted && finite(history_bounce);
    //#endif

    // A running average whose history is capped at `max_history` frames: the
    // exact mean until then, an exponential average after. Screen-space
    // occlusion at a point changes with the view, so the cap shrinks to
    // `view_angle / turn` frames when the direction from the eye to the point
    // turned since the last frame (a still camera keeps the whole history),
    // but not below 2: without averaging, the subset that changes every frame
    // flickers more than uniform sampling's fixed one.
    let to_now = normalize(p - temporal.eye);
    let to_then = normalize(p - temporal.previous_eye);
    let across = cross(to_then, to_now); // `length` is a local here
    let turn = atan2(sqrt(dot(across, across)), dot(to_then, to_now));
    let allowed = select(
        temporal.max_history,
        temporal.view_angle / turn,
        turn * temporal.max_history > temporal.view_angle,
    );
    let shortest = min(2.0, temporal.max_history);
    var cap = clamp(allowed, shortest, temporal.max_history);
    var out_length = 1.0;
    var blended = current;
    //#if ssdo
    var blended_bounce = current_bounce;
    //#endif
    if (accepted) {
        //#if gradient
        // Where the previous frame's samples, re-evaluated now, changed by λ, a
        // history keeps 1/λ frames, at least 2 as above: the largest λ of the
        // 3 × 3 strata around this pixel's, as A-SVGF widens its sparse
        // gradient. Four gathers of 2 × 2 strata, each centred on a corner of
        // this pixel's stratum, cover them (the sampler's clamp to edge
        // repeats the border strata, as a clamp of the indices would).
        let strata = vec2<f32>((size + STRATUM - 1u) / STRATUM);
        let centre = vec2<f32>(pixel / STRATUM);
        var lambda = 0.0;
        for (var k = 0u; k < 4u; k++) {
            let corner = centre + vec2<f32>(f32(k & 1u), f32(k >> 1u));
            let l = textureGather(0, gradient_tex, point_sampler, corner / strata);
            lambda = max(lambda, max(max(l.x, l.y), max(l.z, l.w)));
        }
        if (lambda > 0.0) {
            cap = min(cap, max(1.0 / lambda, shortest));
        }
        //#endif
        // The history counts by the part of its footprint that survived
        // (`length` is the surviving texels' lengths times their bilinear
        // weights, not divided by their sum): one resampled across a depth
        // or normal edge, part of it rejected, counts for less, and this
        // frame's signal for more. An unchanged camera keeps weight 1.
        let inv = 1.0 / weight;
        out_length = min(length, cap - 1.0) + 1.0;
        let a = 1.0 / out_length;
        blended = mix(history * inv, current, a);
        //#if ssdo
        blended_bounce = mix(history_bounce * inv, current_bounce, a);
        //#endif
    }
    textureStore(signal_out, pixel, blended);
    //#if ssdo
    textureStore(bounce_out, pixel, blended_bounce);
    //#endif
    let geometry = vec4<f32>(out_length, distance, encode_octahedral(n));
    textureStore(geometry_out, pixel, select(geometry, vec4<f32>(0.0), background));
}
