// The occlusion estimator: whether the segment from the pixel's point p to a
// sample point s is blocked, judged from the depth buffer: point (the
// paper's), thickness, reach or march; or, in place of segments, the
// visibility bitmask's slices (below). One per variant
// (`Estimator` in variant_key.rs); the README's "Estimators" says what each
// assumes and where it fails. Needs occlusion_inputs.wgsl.

// Weight of a point `delta` behind the visible surface when what the depth
// buffer shows is taken to be 1 / `inv_thickness` thick: 1 inside that slab,
// fading to 0 over a second thickness (free space behind the surface), 0
// within the bias.
fn thickness_weight(delta: f32, bias: f32, inv_thickness: f32) -> f32 {
    if (!(delta > bias)) {
        return 0.0;
    }
    return clamp(2.0 - delta * inv_thickness, 0.0, 1.0);
}

//#if back
// `thickness_weight` of a point `delta` behind a visible surface of its own
// `thickness` (from the back-face layer, beside the depth in `depth_tex`;
// see downsample.wgsl): 1 inside it, fading to 0 behind it over its
// thickness but at most the assumed one (its back is known to a texel, and a
// fade as long as a thick occluder would block the free space behind it).
fn layer_weight(delta: f32, bias: f32, thickness: f32, radius: f32) -> f32 {
    if (!(delta > bias)) {
        return 0.0;
    }
    let fade = min(thickness, frame.thickness * radius);
    return clamp((thickness + fade - delta) / fade, 0.0, 1.0);
}

//#endif
// The occluder of the segment p → s, `reach` × the radius long: xy its uv, z
// the occlusion weight in [0, 1], w the hardware depth there. Off screen,
// behind the camera and the pixel's own texel are open (see project_sample).
// `reach` is the sample's literal in an unrolled variant, so march's step
// count below folds to a constant per sample.
//#if !bitmask
fn sample_occluder(p: vec3<f32>, s: vec3<f32>, reach: f32, pixel: vec2<u32>, radius: f32, bias: f32) -> vec4<f32> {
    //#if march
    // Steps of at most radius / MARCH_STEPS (the variant's) from p to s, each point blocking
    // with its thickness weight: a short segment tests its end point alone,
    // as thickness does. The segment is open only where every point is; its
    // occluder is the point that blocks most.
    //#if !back
    let inv_thickness = 1.0 / (frame.thickness * radius);
    //#endif
    let clip_p = frame.view_proj * vec4<f32>(p, 1.0);
    let clip_s = frame.view_proj * vec4<f32>(s, 1.0);
    let steps = max(u32(ceil(reach * f32(MARCH_STEPS))), 1u);
    var hit = vec4<f32>(0.0);
    var open = 1.0;
    for (var k = 1u; k <= steps; k++) {
        // Projection is linear in clip space: the points are interpolated there.
        let q = project_clip(frame, mix(clip_p, clip_s, f32(k) / f32(steps)), pixel);
        if (q.w != 0.0) {
            //#if back
            let texel = textureSampleLevel(depth_tex, point_sampler, q.xy, 0.0);
            let depth = texel.r;
            let w = layer_weight(q.z - view_distance(frame, depth), bias, texel.g, radius);
            //#else
            let depth = textureSampleLevel(depth_tex, point_sampler, q.xy, 0.0).r;
            let w = thickness_weight(q.z - view_distance(frame, depth), bias, inv_thickness);
            //#endif
            if (w > hit.z) {
                hit = vec4<f32>(q.xy, w, depth);
            }
            open *= 1.0 - w;
        }
    }
    return vec4<f32>(hit.xy, 1.0 - open, hit.w);
    //#else
    let q = project_sample(frame, s, pixel);
    if (q.w == 0.0) {
        return vec4<f32>(0.0);
    }
    //#if back
    let texel = textureSampleLevel(depth_tex, point_sampler, q.xy, 0.0);
    let depth = texel.r;
    //#else
    let depth = textureSampleLevel(depth_tex, point_sampler, q.xy, 0.0).r;
    //#endif
    let delta = q.z - view_distance(frame, depth);
    //#if thickness
    //#if back
    return vec4<f32>(q.xy, layer_weight(delta, bias, texel.g, radius), depth);
    //#else
    return vec4<f32>(q.xy, thickness_weight(delta, bias, 1.0 / (frame.thickness * radius)), depth);
    //#endif
    //#endif
    //#if reach
    // The visible surface hiding s, on the eye ray through it: blocking when
    // it lies within the sample's reach of p, fading out to twice that.
    if (!(delta > bias)) {
        return vec4<f32>(q.xy, 0.0, depth);
    }
    let occluder = world_position(frame, q.xy, depth);
    return vec4<f32>(q.xy, clamp(2.0 - distance(occluder, p) / (reach * radius), 0.0, 1.0), depth);
    //#endif
    //#if point
    // The paper's test: behind the depth buffer is blocked, faded out for
    // occluders farther than the radius.
    return vec4<f32>(q.xy, occlusion_weight(delta, radius, bias), depth);
    //#endif
    //#endif
}
//#endif

//#if bitmask
// The visibility bitmask (Therrien, Levesque and Gilet 2023, "Screen Space
// Indirect Lighting with Visibility Bitmask"). In place of the Halton
// segments: `bitmask_slices()` planes through the pixel's eye ray, each
// marched BITMASK_STEPS (the variant's) times on either side of the pixel. Every depth
// sample occupies, in a mask of 32 equal angular sectors of the slice's half
// circle above the surface, the sectors between the direction of its front
// (the visible surface) and of its back (that surface moved `thickness` ×
// the radius away from the camera, or the back-face layer's thickness). The
// mask is read with the cosine weights of its sectors (the projected solid
// angle a slice stands for), so unoccluded gives exactly 1. Each slice
// reaches its own fraction of the radius in [0.1, 1), as each of the
// truth's rays does.
const BITMASK_STEPS: u32 = 6u; //#param

// Slices a pixel marches: the sample count's depth fetches, rounded, at
// 2 × BITMASK_STEPS a slice (at 6 steps: 10 → 1, 20 → 2, 30 → 3, 40 → 3,
// 50 → 4; at 3: 20 → 3).
fn bitmask_slices() -> u32 {
    return max(1u, (SAMPLE_COUNT + BITMASK_STEPS) / (2u * BITMASK_STEPS));
}

// Per-pixel jitter of the slices' reach, in [0, 1), from a hash independent
// of `pixel_rotation`'s.
fn bitmask_jitter(pixel: vec2<u32>) -> f32 {
    let h = hash_u32(hash_u32(pixel.y ^ hash_u32(pixel.x)) + 2654435769u);
    return f32(h >> 8u) * (1.0 / 16777216.0);
}

// The sectors from angle `lo` to `hi` (radians from the projected normal,
// clamped to the half circle [-π/2, π/2]), rounded to the nearest edges so
// that a surface's own tangent plane occupies none.
fn bitmask_sectors(lo: f32, hi: f32) -> u32 {
    let first = u32(floor(clamp(lo * 0.318309886 + 0.5, 0.0, 1.0) * 32.0 + 0.5));
    let last = u32(floor(clamp(hi * 0.318309886 + 0.5, 0.0, 1.0) * 32.0 + 0.5));
    return insertBits(0u, 4294967295u, first, last - min(first, last));
}

// One slice: its mask, the cosine-weighted open and total measure of its
// sectors (x, y), the slice's weight (the projected normal's length, z);
// for SSDO the environment light through its open sectors and the bounce
// from the sectors its samples occupied, in the same measure.
struct BitmaskSlice {
    measure: vec3<f32>,
    //#if ssdo
    environment: vec3<f32>,
    bounce: vec3<f32>,
    //#endif
}

// Slice `angle` (radians, screen space) through the pixel at `uv` (point p,
// unit normal n, unit vector v towards the eye), marching to `reach` × the
// radius. Its steps lie evenly at k / BITMASK_STEPS of the reach, k = 1 …
// steps: a slice's occupied sectors end at its last sample within reach, and
// steps crowded towards the pixel (spaced as t², as Bevy's are) left the
// blocked span short of the reach (docs/estimators.md).
fn bitmask_slice(
    p: vec3<f32>,
    n: vec3<f32>,
    v: vec3<f32>,
    uv: vec2<f32>,
    depth: f32,
    pixel: vec2<u32>,
    angle: f32,
    reach: f32,
    radius: f32,
    bias: f32,
) -> BitmaskSlice {
    // One texel along the slice's screen direction, and the world offset it
    // makes at the pixel's depth: the slice's axis across the eye ray and the
    // radius in texels.
    let texel = vec2<f32>(cos(angle), sin(angle)) / frame.compute_size;
    let side = world_position(frame, uv + texel, depth) - p;
    let across = normalize(side - v * dot(side, v));
    let radius_texels = reach * radius * inverseSqrt(max(dot(side, side), 1.0e-30));
    // The slice's 2D frame: x the projected normal, y a quarter turn on.
    let nv = dot(n, v);
    let na = dot(n, across);
    let length_n = sqrt(nv * nv + na * na);
    let inv_n = 1.0 / max(length_n, 1.0e-6);
    let x = select(v, (v * nv + across * na) * inv_n, length_n > 1.0e-6);
    let y = select(across, (across * nv - v * na) * inv_n, length_n > 1.0e-6);
    //#if !back
    let back = v * (frame.thickness * radius);
    //#endif

    var mask = 0u;
    var out: BitmaskSlice;
    //#if ssdo
    out.environment = vec3<f32>(0.0);
    out.bounce = vec3<f32>(0.0);
    //#endif
    for (var side_sign = -1.0; side_sign < 2.0; side_sign += 2.0) {
        for (var k = 0u; k < BITMASK_STEPS; k++) {
            let t = f32(k + 1u) / f32(BITMASK_STEPS);
            let step_uv = uv + texel * (side_sign * radius_texels * t);
            // Off screen and the pixel's own texel are open (see project_sample).
            if (!(all(step_uv >= vec2<f32>(0.0)) && all(step_uv <= vec2<f32>(1.0)))
                || all(vec2<u32>(step_uv * frame.compute_size) == pixel)) {
                continue;
            }
            // The texel's centre, where its depth was rasterised: a position
            // made from one texel's depth at another point's uv leaves the
            // surface (by 0.04 of the radius on a grazing plane) and occludes.
            let q_uv = (floor(step_uv * frame.compute_size) + 0.5) / frame.compute_size;
            //#if back
            let q_texel = textureSampleLevel(depth_tex, point_sampler, q_uv, 0.0);
            let q_depth = q_texel.r;
            //#else
            let q_depth = textureSampleLevel(depth_tex, point_sampler, q_uv, 0.0).r;
            //#endif
            if (is_background(frame, q_depth)) {
                continue;
            }
            let delta = world_position(frame, q_uv, q_depth) - p;
            // Beyond the slice's reach, or within the bias of the tangent plane.
            if (!(dot(delta, delta) <= reach * reach * radius * radius) || !(dot(delta, n) > bias)) {
                continue;
            }
            // Slice coordinates, the first as the height over the tangent
            // plane (dot with n / |projected n|, which is dot with x in the
            // slice): the texel centre lies a little off the slice, and
            // must still lie on the horizon when it lies in the tangent plane.
            let front = vec2<f32>(dot(delta, n) * inv_n, dot(delta, y));
            //#if back
            let behind = delta - v * q_texel.g;
            //#else
            let behind = delta - back;
            //#endif
            let rear = vec2<f32>(dot(behind, n) * inv_n, dot(behind, y));
            let a = atan2(front.y, front.x);
            // The back's angle unwrapped from the front's: the turn between them.
            let b = a + atan2(front.x * rear.y - front.y * rear.x, dot(front, rear));
            let sectors = bitmask_sectors(min(a, b), max(a, b));
            //#if ssdo
            let new_sectors = sectors & ~mask;
            if (new_sectors != 0u) {
                // Direct light of the visible surface there, when it faces
                // the pixel, over the new sectors' measure (their count at
                // the cosine weight of the occupied span's middle).
                let nq = decode_normal(textureSampleLevel(normal_tex, point_sampler, q_uv, 0.0).xyz);
                let radiance = occluder_radiance(q_uv);
                let mid = 0.5 * (clamp(a, -1.57079633, 1.57079633) + clamp(b, -1.57079633, 1.57079633));
                let weight = cos(mid) * abs(sin(mid + atan2(na, nv)));
                if (dot(nq, delta) < 0.0) {
                    out.bounce += radiance * (f32(countOneBits(new_sectors)) * weight);
                }
            }
            //#endif
            mask |= sectors;
        }
    }
    // Read the mask: sector i's centre is α = -π/2 + (i + ½)π/32 from the
    // projected normal, its weight cos α |sin(α + γ)| (γ the normal's angle
    // from the eye ray), its direction cos α x + sin α y; (cos α, sin α)
    // turns by π/32 a sector.
    let cos_gamma = select(1.0, nv * inv_n, length_n > 1.0e-6);
    let sin_gamma = select(0.0, na * inv_n, length_n > 1.0e-6);
    var c = 0.0490676743;
    var s = -0.998795456;
    var open = 0.0;
    var total = 0.0;
    for (var i = 0u; i < 32u; i++) {
        let w = c * abs(s * cos_gamma + c * sin_gamma);
        total += w;
        if ((mask & (1u << i)) == 0u) {
            open += w;
            //#if ssdo
            out.environment += w * environment_radiance(frame, c * x + s * y);
            //#endif
        }
        let turned = c * 0.995184727 - s * 0.0980171403;
        s = s * 0.995184727 + c * 0.0980171403;
        c = turned;
    }
    out.measure = vec3<f32>(open, total, max(length_n, 1.0e-6));
    return out;
}

// Unit vector from the pixel's point p (at `uv`) towards the eye, along its
// eye ray: to the near plane's point of the same pixel.
fn toward_eye(uv: vec2<f32>, p: vec3<f32>) -> vec3<f32> {
    return normalize(world_position(frame, uv, 1.0 - frame.background_depth) - p);
}
//#endif
