// The cheapest lighting pass without GI: the in-app resolve's functions
// with a flat ambient term and a flat sky from one uniform (no normal read,
// no sky gradient). The bench reports what ssgi's function adds over it
// beside what it adds over the unoccluded environment (lighting.wgsl's
// `UNOCCLUDED`), which is the app's own pass without GI.

struct FlatAmbient {
    // Irradiance of the flat ambient (rgb).
    irradiance: vec4<f32>,
    // Radiance of the sky (rgb).
    sky: vec4<f32>,
}

@group(1) @binding(0) var<uniform> flat_ambient: FlatAmbient;

fn ssgi_is_sky(depth: f32) -> bool {
    return depth >= 1.0;
}

fn ssgi_sky(pixel: vec2<u32>) -> vec3<f32> {
    return flat_ambient.sky.rgb;
}

// Without GI there is nothing to occlude: both are the flat ambient.
fn ssgi_ambient(pixel: vec2<u32>, depth: f32, normal: vec3<f32>, albedo: vec3<f32>) -> vec3<f32> {
    return ssgi_unoccluded_ambient(normal, albedo);
}

fn ssgi_unoccluded_ambient(normal: vec3<f32>, albedo: vec3<f32>) -> vec3<f32> {
    return albedo * (0.31830989 * flat_ambient.irradiance.rgb);
}
