// The app's lighting (lighting.wgsl) as a pass of its own: one triangle
// over the frame, the radiance into an Rgba16Float target.

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return app_radiance(vec2<u32>(position.xy));
}
