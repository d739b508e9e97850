// The in-app resolve: not a pass but a WGSL module that the app includes in
// its own full-resolution shader (its lighting or tone-mapping pass), which
// already reads the pixel's depth, normal and albedo. Its functions upsample
// the compute-resolution signals at one pixel with the standalone resolve's
// arithmetic (jbu_kernel.wgsl, lighting.wgsl), so the marginal cost of GI in
// that pass is the neighbourhood alone.
//
// The generator keeps only what these functions use, prefixes every name
// with `ssgi_` (so nothing clashes with the app's own), drops the
// validation entry point at the end and puts the bindings in the group the
// app chooses (`ssgi::AmbientModule::source`). Flag `full`: the compute
// resolution is the full one, and the signal is read at the pixel.
//#if full
//#include common.wgsl
//#include neighbourhood.wgsl
//#else
//#include jbu_kernel.wgsl
//#endif
//#include lighting.wgsl

// The method's signals at a pixel, as the standalone upsampling stores them
// (Pipeline::occlusion and Pipeline::bounce): `occlusion` is SSAO's
// visibility in r, or SSDO's environment irradiance in rgb (with its bounce
// summed in, for the lighting alone); `bounce` SSDO's separate bounce, else 0.
struct SsgiSignal {
    occlusion: vec4<f32>,
    bounce: vec4<f32>,
}

// The signals at full-resolution pixel `pixel` of a surface at hardware
// depth `depth` with world normal `normal` (the G-buffer's values there, the
// normal in [-1, 1], not necessarily unit). A background depth gives the
// background's values (visibility 1, no bounce).
fn ssgi_signal(pixel: vec2<u32>, depth: f32, normal: vec3<f32>) -> SsgiSignal {
    if (is_background(frame, depth)) {
        //#if ssao
        return SsgiSignal(vec4<f32>(1.0, 0.0, 0.0, 1.0), vec4<f32>(0.0));
        //#else
        return SsgiSignal(vec4<f32>(0.0, 0.0, 0.0, 1.0), vec4<f32>(0.0));
        //#endif
    }
    //#if full
    let uv = (vec2<f32>(pixel) + 0.5) / frame.full_size;
    var s = SsgiSignal(textureSampleLevel(signal_in, point_sampler, uv, 0.0), vec4<f32>(0.0));
    //#if ssdo
    s.bounce = textureSampleLevel(bounce_in, point_sampler, uv, 0.0);
    //#endif
    return s;
    //#else
    let up = jbu_upsample(vec2<i32>(pixel), depth, decode_normal(normal));
    return SsgiSignal(up.signal, up.bounce);
    //#endif
}

// The ambient irradiance at the pixel: the environment through the open
// directions (SSAO: scaled by the visibility), plus SSDO's bounce.
fn ssgi_irradiance(pixel: vec2<u32>, depth: f32, normal: vec3<f32>) -> vec3<f32> {
    let s = ssgi_signal(pixel, depth, normal);
    return ambient_irradiance(decode_normal(normal), s.occlusion, s.bounce);
}

// The lit ambient: the outgoing radiance of a diffuse surface of `albedo`
// under that irradiance (albedo / π · irradiance), which the app adds to its
// direct light, as ssgi's composite does.
fn ssgi_ambient(pixel: vec2<u32>, depth: f32, normal: vec3<f32>, albedo: vec3<f32>) -> vec3<f32> {
    return lit_ambient(albedo, ssgi_irradiance(pixel, depth, normal));
}

// The lit ambient without GI: the same environment through every direction
// (no occlusion, no bounce), with none of ssgi's textures read. What the app
// would add without GI: a toggle that keeps its sky and lighting, and the
// baseline that the marginal cost of `ssgi_ambient` is measured against.
fn ssgi_unoccluded_ambient(normal: vec3<f32>, albedo: vec3<f32>) -> vec3<f32> {
    return lit_ambient(albedo, environment_irradiance(frame, decode_normal(normal)));
}

// Whether a hardware depth is the background (the far plane, or unusable),
// where the app shows the sky (`ssgi_sky`) rather than a lit surface.
fn ssgi_is_sky(depth: f32) -> bool {
    return is_background(frame, depth);
}

// Radiance of the environment seen through background pixel `pixel`.
fn ssgi_sky(pixel: vec2<u32>) -> vec3<f32> {
    return background_radiance((vec2<f32>(pixel) + 0.5) / frame.full_size).rgb;
}

// Calls every function above, so that validation covers them and the
// generator keeps what they use; removed from the module the app gets.
@fragment
fn ssgi_validate(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<u32>(position.xy);
    let n = vec3<f32>(0.0, 0.0, 1.0);
    let s = ssgi_signal(pixel, position.z, n);
    let lit = ssgi_ambient(pixel, position.z, n, vec3<f32>(0.5)) + ssgi_unoccluded_ambient(n, vec3<f32>(0.5)) + ssgi_sky(pixel);
    return vec4<f32>(lit, select(0.0, 1.0, ssgi_is_sky(position.z))) + s.occlusion + s.bounce;
}
