// The environment light's part of the lighting, from the frame uniforms
// alone: the sky through background pixels, the ambient irradiance from the
// method's signals, and the ambient's outgoing radiance. Shared by the
// standalone composite and resolve (through shade.wgsl) and by the in-app
// resolve (ambient.wgsl), so both light a pixel with the same arithmetic.
// The including template declares `frame`.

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

// Outgoing radiance of a diffuse surface of `albedo` under `ambient`
// irradiance: albedo / π · ambient.
fn lit_ambient(albedo: vec3<f32>, ambient: vec3<f32>) -> vec3<f32> {
    return albedo * (0.31830989 * ambient);
}
