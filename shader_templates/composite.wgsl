// Composite: outgoing radiance = direct + albedo / π · (ambient irradiance),
// where the ambient term is the unoccluded environment (no GI), the
// environment scaled by the SSAO visibility, or SSDO's directional
// environment irradiance plus its bounce. Background pixels show the sky.
//#include common.wgsl

const TILE_SIZE: u32 = 8u; //#param

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(8) var full_depth_tex: texture_2d<f32>;
@group(0) @binding(9) var full_normal_tex: texture_2d<f32>;
@group(0) @binding(12) var albedo_tex: texture_2d<f32>;
@group(0) @binding(6) var direct_tex: texture_2d<f32>;
//#if ssao
@group(0) @binding(4) var occlusion_tex: texture_2d<f32>;
//#endif
//#if ssdo
@group(0) @binding(4) var occlusion_tex: texture_2d<f32>;
@group(0) @binding(13) var bounce_tex: texture_2d<f32>;
//#endif
@group(0) @binding(14) var lighting_out: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.sizes.xy);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let uv = (vec2<f32>(id.xy) + 0.5) / frame.sizes.xy;
    let depth = textureSampleLevel(full_depth_tex, point_sampler, uv, 0.0).r;
    if (is_background(frame, depth)) {
        let far = world_position(frame, uv, frame.depth_params.z);
        let near = world_position(frame, uv, 1.0 - frame.depth_params.z);
        let view_dir = normalize(far - near);
        textureStore(lighting_out, id.xy, vec4<f32>(environment_radiance(frame, view_dir), 1.0));
        return;
    }
    let n = decode_normal(textureSampleLevel(full_normal_tex, point_sampler, uv, 0.0).xyz);
    let albedo = textureSampleLevel(albedo_tex, point_sampler, uv, 0.0).rgb;
    let direct = textureSampleLevel(direct_tex, point_sampler, uv, 0.0).rgb;
    var ambient = environment_irradiance(frame, n);
    //#if ssao
    ambient *= textureSampleLevel(occlusion_tex, point_sampler, uv, 0.0).r;
    //#endif
    //#if ssdo
    ambient = textureSampleLevel(occlusion_tex, point_sampler, uv, 0.0).rgb
        + textureSampleLevel(bounce_tex, point_sampler, uv, 0.0).rgb;
    //#endif
    let radiance = max(direct, vec3<f32>(0.0)) + albedo * (0.31830989 * ambient);
    // Defined output for any input: NaN becomes 0, and values stay within f16 range.
    let finite = clamp(radiance, vec3<f32>(0.0), vec3<f32>(65504.0));
    textureStore(lighting_out, id.xy, vec4<f32>(select(vec3<f32>(0.0), finite, radiance == radiance), 1.0));
}
