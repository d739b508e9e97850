// The surface at a compute-resolution texel, as the filter (bilateral.wgsl)
// and the temporal pass (temporal.wgsl) read their centre: with `guides` (a
// reduced scale) the downsampling's packed guides, view distance and decoded
// normal in one texel, so one fetch where there would be two and a decode;
// at full resolution the depth and normals. The includer declares the
// textures its flags name (`guides_tex`; `depth_tex`, `normal_tex`).
struct Surface {
    // No surface here: the far plane, or a depth the passes cannot use.
    background: bool,
    // Linear view distance.
    distance: f32,
    normal: vec3<f32>,
    // Hardware depth (with `guides`, recovered from the view distance).
    depth: f32,
}

fn surface_at(uv: vec2<f32>) -> Surface {
    //#if guides
    let guide = textureSampleLevel(guides_tex, point_sampler, uv, 0.0);
    return Surface(!(guide.x > 0.0), guide.x, guide.yzw, depth_at_distance(frame, guide.x));
    //#else
    let depth = textureSampleLevel(depth_tex, point_sampler, uv, 0.0).r;
    let normal = decode_normal(textureSampleLevel(normal_tex, point_sampler, uv, 0.0).xyz);
    return Surface(is_background(frame, depth), view_distance(frame, depth), normal, depth);
    //#endif
}
