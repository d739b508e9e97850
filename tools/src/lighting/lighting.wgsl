// The app's own full-resolution lighting, as an app that embeds ssgi has
// it: the G-buffer at the pixel, lit with direct light plus the ambient term
// of the module this follows. That module is ssgi's in-app resolve
// (`ssgi::AmbientModule::source(1)`), or flat_ambient.wgsl, which declares
// the same functions. The arithmetic after the ambient is the composite's
// (shade.wgsl), so the two give the same final image. lighting_pass.wgsl
// makes it a pass of its own; the viewer's display pass
// (viewer/display_final.wgsl) calls it and tone-maps.

// The pass without GI: the module's unoccluded ambient in place of
// `ssgi_ambient` (the same sky, normal and environment; none of ssgi's
// textures read once the pipeline fixes this constant).
override UNOCCLUDED: bool = false;

@group(0) @binding(0) var depth_tex: texture_2d<f32>;
@group(0) @binding(1) var normal_tex: texture_2d<f32>;
@group(0) @binding(2) var albedo_tex: texture_2d<f32>;
@group(0) @binding(3) var direct_tex: texture_2d<f32>;

// Outgoing radiance at full-resolution pixel `pixel`.
fn app_radiance(pixel: vec2<u32>) -> vec4<f32> {
    let depth = textureLoad(depth_tex, pixel, 0).r;
    if (ssgi_is_sky(depth)) {
        return vec4<f32>(ssgi_sky(pixel), 1.0);
    }
    let normal = textureLoad(normal_tex, pixel, 0).xyz;
    let albedo = textureLoad(albedo_tex, pixel, 0).rgb;
    let direct = textureLoad(direct_tex, pixel, 0).rgb;
    var ambient: vec3<f32>;
    if (UNOCCLUDED) {
        ambient = ssgi_unoccluded_ambient(normal, albedo);
    } else {
        ambient = ssgi_ambient(pixel, depth, normal, albedo);
    }
    let radiance = max(direct, vec3<f32>(0.0)) + ambient;
    // Defined output for any input: NaN becomes 0, and values stay within f16 range.
    let finite = clamp(radiance, vec3<f32>(0.0), vec3<f32>(65504.0));
    return vec4<f32>(select(vec3<f32>(0.0), finite, radiance == radiance), 1.0);
}
