// The composite's lighting, shared by composite.wgsl and resolve.wgsl:
// outgoing radiance = direct + albedo / π · (ambient irradiance), where the
// ambient term is the unoccluded environment (no GI), the environment scaled
// by the SSAO visibility, or SSDO's directional environment irradiance plus
// its bounce. Background pixels show the sky.
//
// The including template declares `frame`, `point_sampler`, `albedo_tex`
// and `direct_tex` (full resolution).

// Radiance of the sky seen through background pixel `uv`.
fn background_radiance(uv: vec2<f32>) -> vec4<f32> {
    let far = world_position(frame, uv, frame.background_depth);
    let near = world_position(frame, uv, 1.0 - frame.background_depth);
    return vec4<f32>(environment_radiance(frame, normalize(far - near)), 1.0);
}

// Ambient irradiance on normal n from the method's signals at the pixel
// (`occlusion`: SSAO visibility in r, SSDO's environment term in rgb, or
// with `ambient` SSDO's environment and bounce summed; `bounce`: SSDO's
// bounce in rgb). Method none uses neither.
fn ambient_irradiance(n: vec3<f32>, occlusion: vec4<f32>, bounce: vec4<f32>) -> vec3<f32> {
    var ambient = environment_irradiance(frame, n);
    //#if ssao
    ambient *= occlusion.r;
    //#endif
    //#if ssdo
    ambient = occlusion.rgb + bounce.rgb;
    //#endif
    //#if ambient
    ambient = occlusion.rgb;
    //#endif
    return ambient;
}

// Outgoing radiance of the surface at `uv` under `ambient` irradiance.
fn surface_radiance(uv: vec2<f32>, ambient: vec3<f32>) -> vec4<f32> {
    let albedo = textureSampleLevel(albedo_tex, point_sampler, uv, 0.0).rgb;
    let direct = textureSampleLevel(direct_tex, point_sampler, uv, 0.0).rgb;
    let radiance = max(direct, vec3<f32>(0.0)) + albedo * (0.31830989 * ambient);
    // Defined output for any input: NaN becomes 0, and values stay within f16 range.
    let finite = clamp(radiance, vec3<f32>(0.0), vec3<f32>(65504.0));
    return vec4<f32>(select(vec3<f32>(0.0), finite, radiance == radiance), 1.0);
}
