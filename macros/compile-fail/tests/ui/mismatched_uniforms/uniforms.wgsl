// The uniform structs, twins of `ssgi_templates::uniforms` (src/uniforms.rs):
// the generator checks every variant's structs against those, member by
// member and offset by offset. GenericUniforms is in generic.wgsl.

// Read by every screen-space pass.
struct FrameUniforms {
    view_proj: mat4x4<f32>,
    inv_view_proj: mat4x4<f32>,
    // Environment light: radiance of the sky (above) and of the ground (below), rgb.
    sky: vec4<f32>,
    ground: vec4<f32>,
    // World-space up direction of the environment light (xyz).
    up: vec4<f32>,
    // Swapped against ssgi_templates::uniforms::FrameUniforms: the build must fail.
    bias: f32,
    radius: f32,
    // Bilateral depth sigma, relative to the view distance.
    depth_sigma: f32,
    // Bilateral normal power.
    normal_power: f32,
    // Full and compute resolutions (pixels).
    full_size: vec2<f32>,
    compute_size: vec2<f32>,
    // View distance from hardware depth: 1 / (x * depth + y).
    depth_linearization: vec2<f32>,
    // Depth value of the background (far plane, 1 or 0 for reversed Z).
    background_depth: f32,
    // Strength of SSDO's bounce.
    bounce_strength: f32,
    thickness: f32,
    scale: f32,
    pad1: f32,
    pad2: f32,
}

// The adaptive path's settings, shared by importance.wgsl and classify.wgsl.
// Mirrors `ssgi_templates::uniforms::AdaptiveUniforms`.
struct AdaptiveUniforms {
    // Weights of the normal gradient and of the relative depth gradient.
    normal_weight: f32,
    depth_weight: f32,
    // Target mean samples over the tiles that show geometry.
    budget: f32,
    pad: f32,
    // Tiles across and down.
    tiles: vec2<u32>,
    // Words from one tile list to the next.
    list_stride: u32,
    // Number of levels (sample counts).
    levels: u32,
    // Sample count of each level, ascending (up to MAX_LEVELS).
    counts: array<vec4<u32>, 2>,
}
