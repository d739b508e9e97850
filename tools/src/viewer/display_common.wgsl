// What the viewer's passes to the window share: the view's settings, the
// triangle over the window, and the mapping to display values as
// `ssgi render` writes its PNGs (tools/src/output.rs).

struct View {
    // 0 tonemapped rgb, 1 gray from one channel, 2 normals, 3 view distance, 4 nothing to show,
    // 5 unit directions of the mean vectors in gba (bent normals), 6 motion vectors.
    mode: u32,
    // Mode 1: the channel read (0 r, 3 a).
    channel: u32,
    exposure: f32,
    // 1: the window's format encodes sRGB itself, so write linear values.
    srgb_target: u32,
    // Mode 3: view distance = 1 / (x * depth + y), and the ramp's near and far distances.
    linearization: vec2<f32>,
    distance_range: vec2<f32>,
    far_depth: f32,
    // Window pixels per source texel (1, or a tile's pixels for the tile maps).
    texel_size: f32,
    // Mode 6: the colours saturate at 1 / motion_scale of the frame (output::MOTION_SCALE).
    motion_scale: f32,
    _pad: f32,
}


@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    // One triangle over the window.
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn srgb(v: vec3<f32>) -> vec3<f32> {
    let c = clamp(v, vec3<f32>(0.0), vec3<f32>(1.0));
    return select(1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055, 12.92 * c, c <= vec3<f32>(0.0031308));
}

fn linear(c: vec3<f32>) -> vec3<f32> {
    return select(pow((c + 0.055) / 1.055, vec3<f32>(2.4)), c / 12.92, c <= vec3<f32>(0.04045));
}

// The ACES fit of output::tonemap.
fn tonemap(v: vec3<f32>, exposure: f32) -> vec3<f32> {
    let x = max(v * exposure, vec3<f32>(0.0));
    return srgb((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14));
}
