// The scene renderer's raster passes (the app's side of ssgi): a shadow map
// from the directional light, then the G-buffer with world-space normals,
// albedo, and the shadowed direct light that SSDO bounces.

struct SceneUniforms {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    // xyz: direction towards the light; w: shadow depth bias.
    light_dir: vec4<f32>,
    // rgb: irradiance of the light on a surface facing it.
    light_color: vec4<f32>,
}

@group(0) @binding(0) var<uniform> scene: SceneUniforms;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) albedo: vec3<f32>,
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) albedo: vec3<f32>,
    @location(2) light_clip: vec4<f32>,
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = scene.view_proj * vec4<f32>(v.position, 1.0);
    out.normal = v.normal;
    out.albedo = v.albedo;
    out.light_clip = scene.light_view_proj * vec4<f32>(v.position, 1.0);
    return out;
}

@vertex
fn vs_shadow(@location(0) position: vec3<f32>) -> @builtin(position) vec4<f32> {
    return scene.light_view_proj * vec4<f32>(position, 1.0);
}

struct GBufferOut {
    @location(0) normal: vec4<f32>,
    @location(1) albedo: vec4<f32>,
    @location(2) direct: vec4<f32>,
}

// Percentage-closer filtering of the shadow map over 3 × 3 texels: four
// bilinear comparisons half a texel off the centre (each the hardware's 2 × 2
// filtered compare) weigh the 3 × 3 block with a tent, for four fetches in
// place of nine.
fn shadow(light_clip: vec4<f32>) -> f32 {
    let ndc = light_clip.xyz / light_clip.w;
    let uv = vec2<f32>(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y);
    let texel = 1.0 / vec2<f32>(textureDimensions(shadow_map));
    let reference = ndc.z - scene.light_dir.w;
    var lit = 0.0;
    for (var i = 0; i < 4; i++) {
        let offset = vec2<f32>(f32(i & 1), f32(i >> 1u)) - 0.5;
        lit += textureSampleCompareLevel(shadow_map, shadow_sampler, uv + offset * texel, reference);
    }
    return lit * 0.25;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> GBufferOut {
    // Two-sided: a back face seen through a hole or a sliver shades as a front face.
    var n = normalize(in.normal);
    if (!front) {
        n = -n;
    }
    let cos_l = max(dot(n, scene.light_dir.xyz), 0.0);
    let direct = in.albedo * 0.31830989 * scene.light_color.rgb * cos_l * shadow(in.light_clip);
    var out: GBufferOut;
    out.normal = vec4<f32>(n, 1.0);
    out.albedo = vec4<f32>(in.albedo, 1.0);
    out.direct = vec4<f32>(direct, 1.0);
    return out;
}
