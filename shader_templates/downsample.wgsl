// Depth and normal downsampling to the compute resolution. Each low-resolution
// texel takes one representative full-resolution sample of its SCALE × SCALE
// block (the depth medoid: the sample with the least total depth difference
// to the others) with that sample's normal, so depth is never averaged across
// a geometry edge.
//#include common.wgsl

//#if generic
//#include generic.wgsl
var<private> SCALE: u32;
// Room for the largest block (scale 4).
const BLOCK: u32 = 16u;
//#else
const SCALE: u32 = 2u; //#param
const BLOCK: u32 = SCALE * SCALE;
//#endif
const TILE_SIZE: u32 = 8u; //#param

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(8) var full_depth_tex: texture_2d<f32>;
@group(0) @binding(9) var full_normal_tex: texture_2d<f32>;
//#if back
// With the back-face layer: the depth and, beside it, the thickness of the
// surface it shows (`occluder_thickness`), from the layer at the same
// representative texel, so that the occlusion pass reads both in one fetch
// and does no arithmetic for it. `full`: the layer alone at full resolution
// (scale 1), where the other passes read the app's own depth and normals.
@group(0) @binding(14) var full_back_depth_tex: texture_2d<f32>;
@group(0) @binding(10) var depth_out: texture_storage_2d<rg32float, write>;
//#else
@group(0) @binding(10) var depth_out: texture_storage_2d<r32float, write>;
//#endif
//#if !full
@group(0) @binding(11) var normal_out: texture_storage_2d<rgba16float, write>;
// The joint bilateral upsampling's guides in one texel (jbu_kernel.wgsl):
// view distance (0 on the background) and the decoded normal, so that each
// of its neighbours costs one fetch, no division and no normalisation.
@group(0) @binding(13) var guides_out: texture_storage_2d<rgba32float, write>;
//#endif

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    //#if generic
    SCALE = generic.scale;
    //#endif
    let low_size = vec2<u32>(frame.compute_size);
    if (id.x >= low_size.x || id.y >= low_size.y) {
        return;
    }
    let full_max = vec2<u32>(frame.full_size) - 1u;
    let origin = id.xy * SCALE;
    var depths: array<f32, BLOCK>;
    for (var i = 0u; i < SCALE * SCALE; i++) {
        let q = min(origin + vec2<u32>(i % SCALE, i / SCALE), full_max);
        let d = textureLoad(full_depth_tex, q, 0).r;
        // Unusable depth counts as background, so it is never chosen over geometry.
        depths[i] = select(frame.background_depth, d, d >= 0.0 && d <= 1.0);
    }
    var best = 0u;
    var best_cost = 3.0e38;
    for (var i = 0u; i < SCALE * SCALE; i++) {
        var cost = 0.0;
        for (var j = 0u; j < SCALE * SCALE; j++) {
            cost += abs(depths[i] - depths[j]);
        }
        if (cost < best_cost) {
            best_cost = cost;
            best = i;
        }
    }
    let q = min(origin + vec2<u32>(best % SCALE, best / SCALE), full_max);
    let depth = depths[best];
    //#if !full
    let normal = textureLoad(full_normal_tex, q, 0);
    //#endif
    //#if back
    let thickness = occluder_thickness(depth, textureLoad(full_back_depth_tex, q, 0).r);
    textureStore(depth_out, id.xy, vec4<f32>(depth, thickness, 0.0, 1.0));
    //#else
    textureStore(depth_out, id.xy, vec4<f32>(depth, 0.0, 0.0, 1.0));
    //#endif
    //#if !full
    textureStore(normal_out, id.xy, normal);
    // The normal at the input's precision (normal_out rounds it to f16: for
    // an f16 G-buffer the two decode the same).
    let distance = select(view_distance(frame, depth), 0.0, is_background(frame, depth));
    textureStore(guides_out, id.xy, vec4<f32>(distance, decode_normal(normal.xyz)));
    //#endif
}
//#if back

// The thickness of the surface at hardware depth `depth`, from the back-face
// layer's `back` there: the distance to the nearest back face behind it;
// unbounded (10⁴ radii) where the layer shows no back face at all, a
// single-sided surface with nothing behind it, which a point behind it was
// reached through; the assumed `frame.thickness` × the radius where the
// layer's back is not behind it (a surface seen from its back, a mesh's
// hole). 0 on the background.
fn occluder_thickness(depth: f32, back: f32) -> f32 {
    let radius = frame.radius;
    if (is_background(frame, depth)) {
        return 0.0;
    }
    if (is_background(frame, back)) {
        return 1.0e4 * radius;
    }
    let t = view_distance(frame, back) - view_distance(frame, depth);
    return select(frame.thickness * radius, t, t > 0.0);
}
//#endif
