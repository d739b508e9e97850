// Joint bilateral upsampling (Kopf et al. 2007) of the compute-resolution
// signals to full resolution, guided by the full-resolution depth and
// normals with the same geometry weights as the bilateral filter: the
// kernel (`jbu_upsample`, one full-resolution pixel), its parameters and
// the compute-resolution inputs. Shared by jbu.wgsl (the standalone passes'
// entry point) and ambient.wgsl (the in-app resolve, a function the app's
// own pass calls).
//
// As few live values as possible: llvmpipe runs invocations side by side in
// SIMD lanes, where a vec4 takes four registers, so per-pixel state held
// across the neighbour loop spills (measured: four pixels per invocation in
// vec4 lanes, or in arrays, were slower than this). Each neighbour weighs
// with one exp2 and one log2 (`geometry_log2_weight`). When every neighbour
// is rejected (an isolated pixel) the nearest texel's value is used, never 0/0.
//#include common.wgsl

//#if generic
//#include generic.wgsl
var<private> KERNEL: i32;
var<private> SCALE: u32;
//#else
const KERNEL: i32 = 3; //#param
const SCALE: u32 = 2u; //#param
//#endif

//#include neighbourhood.wgsl
// The compute-resolution guides, packed by the downsampling: view distance
// (0 on the background) and decoded normal.
@group(0) @binding(15) var guides_tex: texture_2d<f32>;

struct Upsampled {
    // With `packed`: SSAO's visibility (r) and bent normal (gba).
    signal: vec4<f32>,
    // SSDO's bounce; 0 for SSAO.
    bounce: vec4<f32>,
    //#if ssdo
    //#if bent
    // SSDO's bent normal: r the open fraction, gba the mean open direction
    // (its input along and across the texels' normals: tangent_bent).
    bent: vec4<f32>,
    //#endif
    //#endif
}

// The signals upsampled to full-resolution pixel `pixel`, a surface at
// hardware depth `depth` (not the background) with decoded normal `n0`.
fn jbu_upsample(pixel: vec2<i32>, depth: f32, n0: vec3<f32>) -> Upsampled {
    let d0 = view_distance(frame, depth);
    let scale0 = depth_scale(frame, d0);

    let low_size = vec2<i32>(frame.compute_size);
    let texel = 1.0 / frame.compute_size;
    // This pixel's centre in low-resolution texel units, and its nearest texel.
    let low = (vec2<f32>(pixel) + 0.5) / f32(SCALE) - 0.5;
    let nearest = clamp(vec2<i32>(floor(low + 0.5)), vec2<i32>(0), low_size - 1);
    let half_kernel = KERNEL / 2;
    // log2 of the spatial Gaussian's factor per squared texel of distance.
    let spatial_log2 = -1.44269504 / (2.0 * 0.5 * 0.5 * f32(half_kernel * half_kernel + 1));

    // SSAO's signal is one channel; the summed SSDO signal feeds only the
    // lighting, which reads its rgb; the separate SSDO signals keep all four.
    //#if ssao
    var sum = 0.0;
    //#endif
    //#if ambient
    var sum = vec3<f32>(0.0);
    //#endif
    //#if ssdo
    var sum = vec4<f32>(0.0);
    //#endif
    //#if ssdo
    var bounce_sum = vec4<f32>(0.0);
    //#endif
    //#if packed
    var sum = vec4<f32>(0.0);
    //#endif
    //#if ssdo
    //#if bent
    var bent_sum = vec4<f32>(0.0);
    //#endif
    //#endif
    var weight_sum = 0.0;
    // Kernel 2 is the bilinear footprint: the four texels around the pixel's
    // centre, weighted bilinearly (and by the geometry). Any other kernel is
    // the KERNEL² texels around the nearest one, weighted by a Gaussian.
    // (textureGather of the footprint measured no faster here: llvmpipe
    // gathers texel by texel.)
    let bilinear = KERNEL == 2;
    let centre = select(nearest, vec2<i32>(floor(low)), bilinear);
    let first = select(-half_kernel, 0, bilinear);
    let last = select(half_kernel, 1, bilinear);
    for (var dy = first; dy <= last; dy++) {
        for (var dx = first; dx <= last; dx++) {
            let q = centre + vec2<i32>(dx, dy);
            if (any(q < vec2<i32>(0)) || any(q >= low_size)) {
                continue;
            }
            let quv = (vec2<f32>(q) + 0.5) * texel;
            let guide = textureSampleLevel(guides_tex, point_sampler, quv, 0.0);
            if (!(guide.x > 0.0)) {
                continue;
            }
            let offset = vec2<f32>(q) - low;
            let geometry = geometry_log2_weight(frame, d0, scale0, n0, guide.x, guide.yzw);
            var w = 0.0;
            if (bilinear) {
                let t = max(vec2<f32>(1.0) - abs(offset), vec2<f32>(0.0));
                w = t.x * t.y * bilateral_weight(geometry);
            } else {
                w = bilateral_weight(dot(offset, offset) * spatial_log2 + geometry);
            }
            //#if ssao
            sum += w * textureSampleLevel(signal_in, point_sampler, quv, 0.0).r;
            //#endif
            //#if ambient
            sum += w * textureSampleLevel(signal_in, point_sampler, quv, 0.0).rgb;
            //#endif
            //#if ssdo
            sum += w * textureSampleLevel(signal_in, point_sampler, quv, 0.0);
            //#endif
            //#if ssdo
            bounce_sum += w * textureSampleLevel(bounce_in, point_sampler, quv, 0.0);
            //#endif
            // The bent normal relative to each texel's normal (onto_normal).
            //#if packed
            sum += w * onto_normal(textureSampleLevel(signal_in, point_sampler, quv, 0.0), guide.yzw, n0);
            //#endif
            //#if ssdo
            //#if bent
            // Along and across each texel's normal (tangent_bent): summed as it is.
            bent_sum += w * textureSampleLevel(bent_in, point_sampler, quv, 0.0);
            //#endif
            //#endif
            weight_sum += w;
        }
    }
    //#if ssdo
    //#if bent
    var up = Upsampled(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    //#else
    var up = Upsampled(vec4<f32>(0.0), vec4<f32>(0.0));
    //#endif
    //#else
    var up = Upsampled(vec4<f32>(0.0), vec4<f32>(0.0));
    //#endif
    if (weight_sum > 1.0e-6) {
        let inv = 1.0 / weight_sum;
        //#if ssao
        up.signal = vec4<f32>(sum * inv, 0.0, 0.0, 1.0);
        //#endif
        //#if ambient
        up.signal = vec4<f32>(sum * inv, 1.0);
        //#endif
        //#if ssdo
        up.signal = sum * inv;
        //#endif
        //#if packed
        up.signal = sum * inv;
        //#endif
        //#if ssdo
        up.bounce = bounce_sum * inv;
        //#if bent
        up.bent = vec4<f32>(up.signal.a, from_tangent(bent_sum * inv, n0));
        //#endif
        //#endif
    } else {
        let nearest_uv = (vec2<f32>(nearest) + 0.5) * texel;
        up.signal = textureSampleLevel(signal_in, point_sampler, nearest_uv, 0.0);
        //#if packed
        let nearest_normal = textureSampleLevel(guides_tex, point_sampler, nearest_uv, 0.0).yzw;
        up.signal = onto_normal(up.signal, nearest_normal, n0);
        //#endif
        //#if ssdo
        up.bounce = textureSampleLevel(bounce_in, point_sampler, nearest_uv, 0.0);
        //#if bent
        up.bent = vec4<f32>(up.signal.a, from_tangent(textureSampleLevel(bent_in, point_sampler, nearest_uv, 0.0), n0));
        //#endif
        //#endif
    }
    return up;
}

