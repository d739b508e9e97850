// Screen-space directional occlusion (Ritschel et al. 2009) with one indirect
// bounce. Per sample direction: when open, the environment light along it
// reaches the pixel; when blocked, the occluder's direct light comes back as
// one colour bounce. Following the paper, the pass stores per-pixel
// irradiance (modulation) terms that are filtered afterwards, not shading.
// With the `ambient` flag (an app that asks for the lighting alone) it stores
// their sum in one signal: the lighting needs only environment + bounce, and
// the filter and resolve are linear in it, so one texture is filtered and
// read where the two-signal layout has two. With `bent`, also the bent
// normal, as ssao.wgsl computes it, as a third signal: at full resolution as
// the output (r the open fraction, gba the bent normal), at a reduced scale
// along and across the texel's normal (`tangent_bent`, common.wgsl).
//#include common.wgsl

//#include occlusion_inputs.wgsl
//#include estimator.wgsl
@group(0) @binding(6) var direct_tex: texture_2d<f32>;
//#if gradient
//#include gradient.wgsl
//#else
// rgb: environment irradiance through open directions, a: open fraction.
@group(0) @binding(5) var visibility_out: texture_storage_2d<rgba16float, write>;
//#if !ambient
// rgb: irradiance of the one-bounce indirect light.
@group(0) @binding(7) var bounce_out: texture_storage_2d<rgba16float, write>;
//#endif
//#endif
//#if bent
@group(0) @binding(21) var bent_out: texture_storage_2d<rgba16float, write>;
//#endif

// Direct radiance of the visible surface at `uv`, the light it bounces:
// non-finite or negative direct light in the app's buffer bounces as 0.
fn occluder_radiance(uv: vec2<f32>) -> vec3<f32> {
    let raw = textureSampleLevel(direct_tex, point_sampler, uv, 0.0).rgb;
    return select(vec3<f32>(0.0), clamp(raw, vec3<f32>(0.0), vec3<f32>(65504.0)), raw == raw);
}

//#if !bitmask
// Irradiance at p (normal n) from the occluder seen at `uv`: its direct
// radiance times the form factor of a disc of the sample's share of the
// hemisphere area, capped at that share's projected solid angle (π / N) so
// that a close occluder cannot blow up.
fn occluder_bounce(p: vec3<f32>, n: vec3<f32>, uv: vec2<f32>, depth: f32, area: f32) -> vec3<f32> {
    let q = world_position(frame, uv, depth);
    let nq = decode_normal(textureSampleLevel(normal_tex, point_sampler, uv, 0.0).xyz);
    let radiance = occluder_radiance(uv);
    let v = p - q;
    let d2 = max(dot(v, v), 1.0e-12);
    let dir = v * inverseSqrt(d2);
    let ff = area * max(dot(nq, dir), 0.0) * max(dot(n, -dir), 0.0) / d2;
    let bounded = min(ff, 3.14159265 / f32(SAMPLE_COUNT));
    return radiance * select(0.0, bounded, bounded == bounded);
}
//#endif

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(
    @builtin(workgroup_id) wg: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
    @builtin(local_invocation_id) local: vec3<u32>,
) {
    //#if gradient
    // stratum, pixel, uv, depth, seed and previous of this invocation's stratum
    //#include gradient_pixel.wgsl
    //#else
    // pixel, uv, depth and seed of this invocation's tile-list entry
    //#include tile_pixel.wgsl
    if (is_background(frame, depth)) {
        textureStore(visibility_out, pixel, vec4<f32>(0.0, 0.0, 0.0, 1.0));
        //#if !ambient
        textureStore(bounce_out, pixel, vec4<f32>(0.0));
        //#endif
        //#if bent
        textureStore(bent_out, pixel, select(vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(0.0), frame.scale > 1.0));
        //#endif
        return;
    }
    //#endif
    let p = world_position(frame, uv, depth);
    let n = decode_normal(textureSampleLevel(normal_tex, point_sampler, uv, 0.0).xyz);
    let angle = pixel_rotation(seed);
    let radius = frame.radius;
    let bias = frame.bias * radius;
    //#if bitmask
    // As in ssao.wgsl; the environment and the bounce are irradiance: π times
    // their weighted share of the slices' total measure.
    let v = toward_eye(uv, p);
    let jitter = bitmask_jitter(pixel);
    let slices = bitmask_slices();
    var open = 0.0;
    var total = 0.0;
    var environment = vec3<f32>(0.0);
    var bounce = vec3<f32>(0.0);
    for (var j = 0u; j < slices; j++) {
        let phi = (f32(j) + angle * 0.159154943) * (3.14159265 / f32(slices));
        let reach = 0.1 + 0.9 * fract(jitter + f32(j) * 0.618033989);
        let part = bitmask_slice(p, n, v, uv, depth, pixel, phi, reach, radius, bias);
        open += part.measure.z * part.measure.x;
        total += part.measure.z * part.measure.y;
        environment += part.measure.z * part.environment;
        bounce += part.measure.z * part.bounce;
    }
    let inv_total = 1.0 / total;
    let visibility = vec4<f32>(environment * (3.14159265 * inv_total), clamp(open * inv_total, 0.0, 1.0));
    bounce *= 3.14159265 * inv_total;
    //#else
    let basis = tangent_frame(n);
    let c = cos(angle);
    let s = sin(angle);
    let area = 3.14159265 * radius * radius / f32(SAMPLE_COUNT);

    var environment = vec3<f32>(0.0);
    var bounce = vec3<f32>(0.0);
    var open = 0.0;
    //#if bent
    var bent = vec3<f32>(0.0);
    //#endif
    //#unroll SAMPLE_COUNT
    {
        let w = basis * vec3<f32>(c * SAMPLE.x - s * SAMPLE.y, s * SAMPLE.x + c * SAMPLE.y, SAMPLE.z);
        let hit = sample_occluder(p, p + w * (SAMPLE.w * radius), SAMPLE.w, pixel, radius, bias);
        environment += environment_radiance(frame, w) * (1.0 - hit.z);
        open += 1.0 - hit.z;
        //#if bent
        bent += (1.0 - hit.z) * w;
        //#endif
        if (hit.z > 0.0) {
            bounce += hit.z * occluder_bounce(p, n, hit.xy, hit.w, area);
        }
    }
    //#endunroll
    let inv_n = 1.0 / f32(SAMPLE_COUNT);
    let visibility = vec4<f32>(environment * (3.14159265 * inv_n), clamp(open * inv_n, 0.0, 1.0));
    //#if bent
    let b = bent * inv_n;
    textureStore(bent_out, pixel, select(vec4<f32>(visibility.a, b), tangent_bent(b, n), frame.scale > 1.0));
    //#endif
    //#endif
    //#if gradient
    // The signal the temporal pass accumulates: with `ambient`, the sum.
    //#if ambient
    store_gradient(stratum, luminance(previous.rgb), luminance(visibility.rgb + bounce * frame.bounce_strength));
    //#else
    store_gradient(stratum, luminance(previous.rgb), luminance(visibility.rgb));
    //#endif
    //#else
    //#if ambient
    textureStore(visibility_out, pixel, visibility + vec4<f32>(bounce * frame.bounce_strength, 0.0));
    //#else
    textureStore(visibility_out, pixel, visibility);
    textureStore(bounce_out, pixel, vec4<f32>(bounce * frame.bounce_strength, 1.0));
    //#endif
    //#endif
}
