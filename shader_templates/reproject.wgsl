// Where the surface at `uv` was in the previous frame's uv: the app's motion
// vectors with `motion` (`motion_tex`, full resolution, this frame's uv
// minus the previous frame's), else its world point's `clip` position
// through the previous camera (static geometry). Included by temporal.wgsl
// and gradient.wgsl, which declare `motion_tex`.
fn reprojected_uv(uv: vec2<f32>, clip: vec4<f32>) -> vec2<f32> {
    //#if motion
    return uv - textureSampleLevel(motion_tex, point_sampler, uv, 0.0).xy;
    //#else
    return vec2<f32>(0.5 + 0.5 * clip.x / clip.w, 0.5 - 0.5 * clip.y / clip.w);
    //#endif
}
