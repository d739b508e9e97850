// The app's own full-resolution lighting pass, as an app that embeds ssgi
// has one: it reads its G-buffer at the pixel and lights it, direct light
// plus the ambient term of the module it is appended to. That module is
// ssgi's in-app resolve (`ssgi::AmbientModule::source(1)`), or, to time the
// pass without GI, flat_ambient.wgsl, which declares the same functions.
// The arithmetic after the ambient is the composite's (shade.wgsl), so the
// two give the same final image.

@group(0) @binding(0) var depth_tex: texture_2d<f32>;
@group(0) @binding(1) var normal_tex: texture_2d<f32>;
@group(0) @binding(2) var albedo_tex: texture_2d<f32>;
@group(0) @binding(3) var direct_tex: texture_2d<f32>;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle over the frame.
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<u32>(position.xy);
    let depth = textureLoad(depth_tex, pixel, 0).r;
    if (ssgi_is_sky(depth)) {
        return vec4<f32>(ssgi_sky(pixel), 1.0);
    }
    let normal = textureLoad(normal_tex, pixel, 0).xyz;
    let albedo = textureLoad(albedo_tex, pixel, 0).rgb;
    let direct = textureLoad(direct_tex, pixel, 0).rgb;
    let radiance = max(direct, vec3<f32>(0.0)) + ssgi_ambient(pixel, depth, normal, albedo);
    // Defined output for any input: NaN becomes 0, and values stay within f16 range.
    let finite = clamp(radiance, vec3<f32>(0.0), vec3<f32>(65504.0));
    return vec4<f32>(select(vec3<f32>(0.0), finite, radiance == radiance), 1.0);
}
