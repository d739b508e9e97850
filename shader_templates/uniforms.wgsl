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
    // Sampling radius (world units).
    radius: f32,
    // Depth bias, a fraction of the radius.
    bias: f32,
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
    // The thickness and march estimators' assumed surface thickness, a
    // fraction of the radius.
    thickness: f32,
    // The compute resolution's reduction: 1 at full resolution, 2 at half.
    scale: f32,
    pad1: f32,
    pad2: f32,
}

// The temporal accumulation's settings (temporal.wgsl).
struct TemporalUniforms {
    // The previous frame's projection × view.
    previous_view_proj: mat4x4<f32>,
    // 1 when the history may be read, 0 after a reset or a resize.
    history_valid: u32,
    // Longest history (frames): the running average's cap.
    max_history: f32,
    // Largest relative view-distance difference of a history texel.
    depth_tolerance: f32,
    // Smallest cosine between a history texel's normal and the pixel's.
    normal_threshold: f32,
    // This frame's eye (world space).
    eye: vec3<f32>,
    // The view angle a history may span (radians, may be infinite).
    view_angle: f32,
    // The previous frame's eye (world space).
    previous_eye: vec3<f32>,
    // The temporal gradient's gain (gradient.wgsl).
    gradient_gain: f32,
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
