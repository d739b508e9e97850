// The occlusion estimator: whether the segment from the pixel's point p to a
// sample point s is blocked, judged from the depth buffer: point (the
// paper's), thickness, reach or march. One per variant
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

// The occluder of the segment p → s, `reach` × the radius long: xy its uv, z
// the occlusion weight in [0, 1], w the hardware depth there. Off screen,
// behind the camera and the pixel's own texel are open (see project_sample).
// `reach` is the sample's literal in an unrolled variant, so march's step
// count below folds to a constant per sample.
fn sample_occluder(p: vec3<f32>, s: vec3<f32>, reach: f32, pixel: vec2<u32>, radius: f32, bias: f32) -> vec4<f32> {
    //#if march
    // Steps of at most radius / MARCH_STEPS from p to s, each point blocking
    // with its thickness weight: a short segment tests its end point alone,
    // as thickness does. The segment is open only where every point is; its
    // occluder is the point that blocks most.
    let inv_thickness = 1.0 / (frame.thickness * radius);
    let clip_p = frame.view_proj * vec4<f32>(p, 1.0);
    let clip_s = frame.view_proj * vec4<f32>(s, 1.0);
    let steps = max(u32(ceil(reach * f32(MARCH_STEPS))), 1u);
    var hit = vec4<f32>(0.0);
    var open = 1.0;
    for (var k = 1u; k <= steps; k++) {
        // Projection is linear in clip space: the points are interpolated there.
        let q = project_clip(frame, mix(clip_p, clip_s, f32(k) / f32(steps)), pixel);
        if (q.w != 0.0) {
            let depth = textureSampleLevel(depth_tex, point_sampler, q.xy, 0.0).r;
            let w = thickness_weight(q.z - view_distance(frame, depth), bias, inv_thickness);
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
    let depth = textureSampleLevel(depth_tex, point_sampler, q.xy, 0.0).r;
    let delta = q.z - view_distance(frame, depth);
    //#if thickness
    return vec4<f32>(q.xy, thickness_weight(delta, bias, 1.0 / (frame.thickness * radius)), depth);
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
