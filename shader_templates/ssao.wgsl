// Screen-space ambient occlusion: the fraction of Halton directions whose
// segment to the sample point the estimator finds open, cosine-weighted by
// construction of the sample set.
//#include common.wgsl

//#include occlusion_inputs.wgsl
//#include estimator.wgsl
@group(0) @binding(5) var occlusion_out: texture_storage_2d<r32float, write>;

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(
    @builtin(workgroup_id) wg: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
    @builtin(local_invocation_id) local: vec3<u32>,
) {
    // pixel, uv and depth of this invocation's tile-list entry
    //#include tile_pixel.wgsl
    if (is_background(frame, depth)) {
        textureStore(occlusion_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 1.0));
        return;
    }
    let p = world_position(frame, uv, depth);
    let basis = tangent_frame(decode_normal(textureSampleLevel(normal_tex, point_sampler, uv, 0.0).xyz));
    let angle = pixel_rotation(pixel);
    let c = cos(angle);
    let s = sin(angle);
    let radius = frame.radius;
    let bias = frame.bias * radius;

    var occlusion = 0.0;
    //#unroll SAMPLE_COUNT
    {
        let d = vec3<f32>(c * SAMPLE.x - s * SAMPLE.y, s * SAMPLE.x + c * SAMPLE.y, SAMPLE.z);
        occlusion += sample_occluder(p, p + basis * d * (SAMPLE.w * radius), SAMPLE.w, pixel, radius, bias).z;
    }
    //#endunroll
    let visibility = clamp(1.0 - occlusion / f32(SAMPLE_COUNT), 0.0, 1.0);
    textureStore(occlusion_out, pixel, vec4<f32>(visibility, 0.0, 0.0, 1.0));
}
