// The scene renderer's motion vectors, for scenes with a moving part: each
// pixel's uv this frame minus its uv last frame (y down), as ssgi's
// `Inputs::motion` takes them, and in z the point's view distance last frame
// (for judging which pixels show a point the last frame showed).

struct MotionUniforms {
    view_proj: mat4x4<f32>,
    previous_view_proj: mat4x4<f32>,
    // xyz: how far this draw's vertices moved since last frame.
    moved: vec4<f32>,
}

@group(0) @binding(0) var<uniform> motion: MotionUniforms;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) now: vec4<f32>,
    @location(1) then: vec4<f32>,
}

@vertex
fn vs_motion(@location(0) position: vec3<f32>) -> VertexOut {
    var out: VertexOut;
    out.clip = motion.view_proj * vec4<f32>(position, 1.0);
    out.now = out.clip;
    out.then = motion.previous_view_proj * vec4<f32>(position - motion.moved.xyz, 1.0);
    return out;
}

fn uv_of(clip: vec4<f32>) -> vec2<f32> {
    return vec2<f32>(0.5 + 0.5 * clip.x / clip.w, 0.5 - 0.5 * clip.y / clip.w);
}

@fragment
fn fs_motion(in: VertexOut) -> @location(0) vec4<f32> {
    return vec4<f32>(uv_of(in.now) - uv_of(in.then), in.then.w, 1.0);
}
