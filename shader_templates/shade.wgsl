// The composite's lighting, shared by composite.wgsl and resolve.wgsl:
// outgoing radiance = direct + albedo / π · (ambient irradiance), where the
// ambient term is the unoccluded environment (no GI), the environment scaled
// by the SSAO visibility, or SSDO's directional environment irradiance plus
// its bounce (lighting.wgsl). Background pixels show the sky.
//
// The including template declares `frame`, `point_sampler`, `albedo_tex`
// and `direct_tex` (full resolution).
//#include lighting.wgsl

// Outgoing radiance of the surface at `uv` under `ambient` irradiance.
fn surface_radiance(uv: vec2<f32>, ambient: vec3<f32>) -> vec4<f32> {
    let albedo = textureSampleLevel(albedo_tex, point_sampler, uv, 0.0).rgb;
    let direct = textureSampleLevel(direct_tex, point_sampler, uv, 0.0).rgb;
    let radiance = max(direct, vec3<f32>(0.0)) + lit_ambient(albedo, ambient);
    // Defined output for any input: NaN becomes 0, and values stay within f16 range.
    let finite = clamp(radiance, vec3<f32>(0.0), vec3<f32>(65504.0));
    return vec4<f32>(select(vec3<f32>(0.0), finite, radiance == radiance), 1.0);
}
