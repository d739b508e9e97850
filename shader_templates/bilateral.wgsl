// Geometry-aware bilateral filter (Reinbothe et al. 2009): a KERNEL × KERNEL
// Gaussian whose weights are cut by depth and normal differences, so the
// noise of few samples is removed without blurring across geometry edges.
// The centre always has weight 1, so the sum never divides 0 by 0.
// AXIS 2 is the 2D kernel; 0 and 1 are the horizontal and vertical passes of
// the separable approximation (each pass weighs against its own centre).
// With `guides` (a reduced scale) the geometry is the downsampling's packed
// guides, view distance and decoded normal in one texel: one fetch a
// neighbour, no division, no normalisation. With `bent`, the bent normal
// is averaged relative to each neighbour's normal (onto_normal): packed
// with SSAO's visibility (`packed`), or SSDO's third signal, which at a
// reduced scale (`tangent`) is kept along and across its texel's normal, so
// that it is summed as it is (`tangent_bent`, common.wgsl).
//
// The bent normal's direction is not the kernel's mean but its weighted
// local linear fit at the centre (the mean plus the fitted slope's
// correction, from the same weights and the neighbours' offsets). Near a
// crease the bent normal turns steadily over the kernel, and the crease's
// other face cuts the kernel on one side: the mean then leans towards the
// less bent texels left on the other side, the fit does not. Where the
// kernel leaves too few offsets to fit a slope, it is the mean.
//#include common.wgsl

//#if generic
//#include generic.wgsl
var<private> KERNEL: i32;
//#else
const KERNEL: i32 = 7; //#param
//#endif
const AXIS: u32 = 2u; //#param
const TILE_SIZE: u32 = 8u; //#param

//#include neighbourhood.wgsl
//#include surface.wgsl
//#if guides
@group(0) @binding(15) var guides_tex: texture_2d<f32>;
//#endif
// SSAO: r32float visibility (`packed`: rgba16float, r the visibility, gba
// the bent normal); SSDO: rgba16float environment (and its bounce, or with
// `ambient` the two summed in one signal).
//#if ssao
@group(0) @binding(5) var signal_out: texture_storage_2d<r32float, write>;
//#else
@group(0) @binding(5) var signal_out: texture_storage_2d<rgba16float, write>;
//#endif
//#if ssdo
@group(0) @binding(7) var bounce_out: texture_storage_2d<rgba16float, write>;
//#if bent
@group(0) @binding(21) var bent_out: texture_storage_2d<rgba16float, write>;
//#endif
//#endif

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    //#if generic
    KERNEL = i32(generic.filter_kernel);
    //#endif
    let size = vec2<i32>(frame.compute_size);
    let pixel = vec2<i32>(id.xy);
    if (pixel.x >= size.x || pixel.y >= size.y) {
        return;
    }
    let texel = 1.0 / frame.compute_size;
    let uv = (vec2<f32>(pixel) + 0.5) * texel;
    let center_signal = textureSampleLevel(signal_in, point_sampler, uv, 0.0);
    //#if ssdo
    let center_bounce = textureSampleLevel(bounce_in, point_sampler, uv, 0.0);
    //#if bent
    let center_bent = textureSampleLevel(bent_in, point_sampler, uv, 0.0);
    //#endif
    //#endif
    let surface = surface_at(uv);
    // A background texel keeps its signal: selected at the one store of each
    // output, not stored in a branch of its own, since llvmpipe runs both
    // sides of a branch under a mask.
    let background = surface.background;
    let d0 = surface.distance;
    let n0 = surface.normal;
    let scale0 = depth_scale(frame, d0);

    let half_kernel = KERNEL / 2;
    let sigma = 0.5 * f32(half_kernel) + 0.5;
    // log2 of the spatial Gaussian's factor per squared texel of distance.
    let spatial_log2 = -1.44269504 / (2.0 * sigma * sigma);
    // Only the channels the signal carries: SSAO's one; the summed SSDO
    // signal's rgb (it feeds only the lighting); the separate SSDO signals' four.
    //#if ssao
    var sum = 0.0;
    //#endif
    //#if ambient
    var sum = vec3<f32>(0.0);
    //#endif
    //#if packed
    var sum = vec4<f32>(0.0);
    //#endif
    //#if ssdo
    var sum = vec4<f32>(0.0);
    var bounce_sum = vec4<f32>(0.0);
    //#if bent
    var bent_sum = vec4<f32>(0.0);
    //#endif
    //#endif
    var weight_sum = 0.0;
    //#if bent
    // The fit's sums over the neighbours' offsets o = (x, y): Σ w x, Σ w y;
    // Σ w x², Σ w x y, Σ w y²; Σ w x b and Σ w y b of the bent normal b.
    // The separable passes' offsets lie along their axis, in x.
    var s_o = vec2<f32>(0.0);
    var s_oo = vec3<f32>(0.0);
    var s_xb = vec4<f32>(0.0);
    var s_yb = vec4<f32>(0.0);
    //#if tangent
    // Σ w x a and Σ w y a of SSDO's visibility (the signal's a): the fit's own.
    var s_xa = 0.0;
    var s_ya = 0.0;
    //#endif
    //#endif
    let reach_y = select(half_kernel, 0, AXIS == 0u);
    let reach_x = select(half_kernel, 0, AXIS == 1u);
    // The kernel's loop stays behind the branch: a group of background
    // texels alone leaves it at once.
    if (!background) {
        for (var dy = -reach_y; dy <= reach_y; dy++) {
            for (var dx = -reach_x; dx <= reach_x; dx++) {
                let q = pixel + vec2<i32>(dx, dy);
                if (q.x < 0 || q.y < 0 || q.x >= size.x || q.y >= size.y) {
                    continue;
                }
                let quv = (vec2<f32>(q) + 0.5) * texel;
                //#if guides
                let qg = textureSampleLevel(guides_tex, point_sampler, quv, 0.0);
                if (!(qg.x > 0.0)) {
                    continue;
                }
                let geometry = geometry_log2_weight(frame, d0, scale0, n0, qg.x, qg.yzw);
                //#else
                let qd = textureSampleLevel(depth_tex, point_sampler, quv, 0.0).r;
                if (is_background(frame, qd)) {
                    continue;
                }
                let qn = decode_normal(textureSampleLevel(normal_tex, point_sampler, quv, 0.0).xyz);
                let geometry = geometry_log2_weight(frame, d0, scale0, n0, view_distance(frame, qd), qn);
                //#endif
                //#if bent
                //#if guides
                let nq = qg.yzw;
                //#else
                let nq = qn;
                //#endif
                //#endif
                let w = bilateral_weight(f32(dx * dx + dy * dy) * spatial_log2 + geometry);
                //#if ssao
                sum += w * textureSampleLevel(signal_in, point_sampler, quv, 0.0).r;
                //#endif
                //#if ambient
                sum += w * textureSampleLevel(signal_in, point_sampler, quv, 0.0).rgb;
                //#endif
                //#if packed
                let b = onto_normal(textureSampleLevel(signal_in, point_sampler, quv, 0.0), nq, n0);
                sum += w * b;
                //#endif
                //#if ssdo
                let s = textureSampleLevel(signal_in, point_sampler, quv, 0.0);
                sum += w * s;
                bounce_sum += w * textureSampleLevel(bounce_in, point_sampler, quv, 0.0);
                //#if bent
                //#if tangent
                let b = textureSampleLevel(bent_in, point_sampler, quv, 0.0);
                //#else
                let b = onto_normal(textureSampleLevel(bent_in, point_sampler, quv, 0.0), nq, n0);
                //#endif
                bent_sum += w * b;
                //#endif
                //#endif
                //#if bent
                if (AXIS == 2u) {
                    let o = vec2<f32>(f32(dx), f32(dy));
                    s_o += w * o;
                    s_oo += w * vec3<f32>(o.x * o.x, o.x * o.y, o.y * o.y);
                    s_xb += (w * o.x) * b;
                    s_yb += (w * o.y) * b;
                    //#if tangent
                    s_xa += (w * o.x) * s.a;
                    s_ya += (w * o.y) * s.a;
                    //#endif
                } else {
                    let x = f32(dx + dy);
                    s_o.x += w * x;
                    s_oo.x += w * x * x;
                    s_xb += (w * x) * b;
                    //#if tangent
                    s_xa += (w * x) * s.a;
                    //#endif
                }
                //#endif
                weight_sum += w;
            }
        }
    }
    // weight_sum >= 1: the centre is always accepted with weight 1.
    let inv = 1.0 / max(weight_sum, 1.0);
    //#if ssao
    textureStore(signal_out, pixel, select(vec4<f32>(sum * inv, 0.0, 0.0, 1.0), center_signal, background));
    //#endif
    //#if ambient
    textureStore(signal_out, pixel, select(vec4<f32>(sum * inv, 1.0), center_signal, background));
    //#endif
    //#if bent
    //#if packed
    let bent_sums = sum;
    //#else
    let bent_sums = bent_sum;
    //#endif
    let fit = fit_at_centre(bent_sums, inv, weight_sum, s_o, s_oo, s_xb, s_yb);
    //#if tangent
    // Along and across the texels' normals: the fitted vector on this
    // texel's normal, its own visibility the fit of the signal's a.
    let visibility = sum.a * inv;
    let a = vec4<f32>(sum.a, 0.0, 0.0, 0.0);
    let fit_visibility = fit_at_centre(a, inv, weight_sum, s_o, s_oo, vec4<f32>(s_xa, 0.0, 0.0, 0.0), vec4<f32>(s_ya, 0.0, 0.0, 0.0)).r;
    let bent = tangent_bent(held_to(visibility, fit_visibility, from_tangent(fit, n0)), n0);
    //#else
    let visibility = bent_sums.r * inv;
    let bent = vec4<f32>(visibility, held_to(visibility, fit.r, fit.gba));
    //#endif
    //#endif
    //#if packed
    textureStore(signal_out, pixel, select(bent, center_signal, background));
    //#endif
    //#if ssdo
    textureStore(signal_out, pixel, select(sum * inv, center_signal, background));
    textureStore(bounce_out, pixel, select(bounce_sum * inv, center_bounce, background));
    //#if bent
    textureStore(bent_out, pixel, select(bent, center_bent, background));
    //#endif
    //#endif
}

//#if bent
// The bent normal at the centre (offset 0) by the weighted least-squares fit
// b ≈ c + g·o over the kernel, from the sums above (`sums` = Σ w b, `s` =
// Σ w, `inv` the mean's normalisation): c, by Cramer's rule on the normal
// equations. The mean where the offsets do not determine a slope (all on
// one point, or in 2D on one line).
fn fit_at_centre(
    sums: vec4<f32>,
    inv: f32,
    s: f32,
    s_o: vec2<f32>,
    s_oo: vec3<f32>,
    s_xb: vec4<f32>,
    s_yb: vec4<f32>,
) -> vec4<f32> {
    var fit = sums * inv;
    if (AXIS == 2u) {
        let c0 = s_oo.x * s_oo.z - s_oo.y * s_oo.y;
        let c1 = s_oo.y * s_o.y - s_o.x * s_oo.z;
        let c2 = s_o.x * s_oo.y - s_oo.x * s_o.y;
        let det = s * c0 + s_o.x * c1 + s_o.y * c2;
        if (det > 1.0e-4 * s * s_oo.x * s_oo.z) {
            fit = (c0 * sums + c1 * s_xb + c2 * s_yb) / det;
        }
    } else {
        let det = s * s_oo.x - s_o.x * s_o.x;
        if (det > 1.0e-4 * s * s_oo.x) {
            fit = (s_oo.x * sums - s_o.x * s_xb) / det;
        }
    }
    return fit;
}

// The fitted direction at the mean's `visibility` (the one that is stored):
// it keeps its length relative to the fit's own visibility, at most 1, as a
// mean's is.
fn held_to(visibility: f32, fit_visibility: f32, direction: vec3<f32>) -> vec3<f32> {
    let scale = max(fit_visibility, sqrt(dot(direction, direction)));
    return select(vec3<f32>(0.0), direction * (visibility / scale), scale > 0.0);
}
//#endif
