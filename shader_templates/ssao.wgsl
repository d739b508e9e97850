// Screen-space ambient occlusion: the fraction of Halton directions whose
// segment to the sample point the estimator finds open, cosine-weighted by
// construction of the sample set. With `bent`, also the bent normal: the
// mean of the open directions, world space, unnormalised (its length is at
// most the visibility, so the filter and upsampling average it linearly),
// packed with the visibility in one rgba16float signal (r the visibility,
// gba the bent normal).
//#include common.wgsl

//#include occlusion_inputs.wgsl
//#include estimator.wgsl
//#if gradient
//#include gradient.wgsl
//#else
//#if bent
@group(0) @binding(5) var occlusion_out: texture_storage_2d<rgba16float, write>;
//#else
@group(0) @binding(5) var occlusion_out: texture_storage_2d<r32float, write>;
//#endif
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
        //#if bent
        textureStore(occlusion_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 0.0));
        //#else
        textureStore(occlusion_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 1.0));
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
    // Slices spread over a half turn from the pixel's rotation; each slice's
    // weight is its projected normal's length.
    let v = toward_eye(uv, p);
    let jitter = bitmask_jitter(pixel);
    let slices = bitmask_slices();
    var open = 0.0;
    var total = 0.0;
    for (var j = 0u; j < slices; j++) {
        let phi = (f32(j) + angle * 0.159154943) * (3.14159265 / f32(slices));
        let reach = 0.1 + 0.9 * fract(jitter + f32(j) * 0.618033989);
        let m = bitmask_slice(p, n, v, uv, depth, pixel, phi, reach, radius, bias).measure;
        open += m.z * m.x;
        total += m.z * m.y;
    }
    textureStore(occlusion_out, pixel, vec4<f32>(clamp(open / total, 0.0, 1.0), 0.0, 0.0, 1.0));
    //#else
    let basis = tangent_frame(n);
    let c = cos(angle);
    let s = sin(angle);

    var occlusion = 0.0;
    //#if bent
    // In the tangent frame, turned to world space once after the loop.
    var bent = vec3<f32>(0.0);
    //#unroll SAMPLE_COUNT
    {
        let d = vec3<f32>(c * SAMPLE.x - s * SAMPLE.y, s * SAMPLE.x + c * SAMPLE.y, SAMPLE.z);
        let blocked = sample_occluder(p, p + basis * d * (SAMPLE.w * radius), SAMPLE.w, pixel, radius, bias).z;
        occlusion += blocked;
        bent += (1.0 - blocked) * d;
    }
    //#endunroll
    let visibility = clamp(1.0 - occlusion / f32(SAMPLE_COUNT), 0.0, 1.0);
    textureStore(occlusion_out, pixel, vec4<f32>(visibility, basis * bent / f32(SAMPLE_COUNT)));
    //#else
    //#unroll SAMPLE_COUNT
    {
        let d = vec3<f32>(c * SAMPLE.x - s * SAMPLE.y, s * SAMPLE.x + c * SAMPLE.y, SAMPLE.z);
        occlusion += sample_occluder(p, p + basis * d * (SAMPLE.w * radius), SAMPLE.w, pixel, radius, bias).z;
    }
    //#endunroll
    let visibility = clamp(1.0 - occlusion / f32(SAMPLE_COUNT), 0.0, 1.0);
    //#if gradient
    store_gradient(stratum, previous.r, visibility);
    //#else
    textureStore(occlusion_out, pixel, vec4<f32>(visibility, 0.0, 0.0, 1.0));
    //#endif
    //#endif
    //#endif
}
