// Joint bilateral upsampling (Kopf et al. 2007) of the compute-resolution
// signals to full resolution, guided by the full-resolution depth and
// normals with the same geometry weights as the bilateral filter: the
// parameters, inputs and entry point shared by upsample.wgsl (which stores
// the upsampled signals) and resolve.wgsl (which lights the pixel with them
// and stores only the lighting). Each declares its outputs and what to do
// with a pixel:
// `fn jbu_store(pixel: vec2<i32>, uv: vec2<f32>, n: vec3<f32>, up: Upsampled)`
// and `fn jbu_store_background(pixel: vec2<i32>, uv: vec2<f32>)`.
//
// One invocation per full-resolution pixel, and as few live values as
// possible: llvmpipe runs invocations side by side in SIMD lanes, where a
// vec4 takes four registers, so per-pixel state held across the neighbour
// loop spills (measured: four pixels per invocation in vec4 lanes, or in
// arrays, were slower than this). Each neighbour weighs with one exp2 and one
// log2 (`geometry_log2_weight`). When every neighbour is rejected (an
// isolated pixel) the nearest texel's value is used, never 0/0.
//#include common.wgsl

//#if generic
//#include generic.wgsl
var<private> KERNEL: i32;
var<private> SCALE: u32;
//#else
const KERNEL: i32 = 3; //#param
const SCALE: u32 = 2u; //#param
//#endif
const TILE_SIZE: u32 = 8u; //#param

//#include neighbourhood.wgsl
@group(0) @binding(8) var full_depth_tex: texture_2d<f32>;
@group(0) @binding(9) var full_normal_tex: texture_2d<f32>;

// One invocation per full-resolution pixel.
@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    //#if generic
    KERNEL = i32(generic.upsample_kernel);
    SCALE = generic.scale;
    //#endif
    if (any(vec2<f32>(id.xy) >= frame.full_size)) {
        return;
    }
    jbu_resolve_pixel(vec2<i32>(id.xy));
}

struct Upsampled {
    signal: vec4<f32>,
    // SSDO's bounce; 0 for SSAO.
    bounce: vec4<f32>,
}

fn jbu_resolve_pixel(pixel: vec2<i32>) {
    let uv = (vec2<f32>(pixel) + 0.5) / frame.full_size;
    let depth = textureSampleLevel(full_depth_tex, point_sampler, uv, 0.0).r;
    if (is_background(frame, depth)) {
        jbu_store_background(pixel, uv);
        return;
    }
    let d0 = view_distance(frame, depth);
    let scale0 = depth_scale(frame, d0);
    let n0 = decode_normal(textureSampleLevel(full_normal_tex, point_sampler, uv, 0.0).xyz);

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
    var weight_sum = 0.0;
    for (var dy = -half_kernel; dy <= half_kernel; dy++) {
        for (var dx = -half_kernel; dx <= half_kernel; dx++) {
            let q = nearest + vec2<i32>(dx, dy);
            if (any(q < vec2<i32>(0)) || any(q >= low_size)) {
                continue;
            }
            let quv = (vec2<f32>(q) + 0.5) * texel;
            let qd = textureSampleLevel(depth_tex, point_sampler, quv, 0.0).r;
            if (is_background(frame, qd)) {
                continue;
            }
            let qn = decode_normal(textureSampleLevel(normal_tex, point_sampler, quv, 0.0).xyz);
            let offset = vec2<f32>(q) - low;
            let geometry = geometry_log2_weight(frame, d0, scale0, n0, view_distance(frame, qd), qn);
            let w = bilateral_weight(dot(offset, offset) * spatial_log2 + geometry);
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
            weight_sum += w;
        }
    }
    var up = Upsampled(vec4<f32>(0.0), vec4<f32>(0.0));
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
        //#if ssdo
        up.bounce = bounce_sum * inv;
        //#endif
    } else {
        let nearest_uv = (vec2<f32>(nearest) + 0.5) * texel;
        up.signal = textureSampleLevel(signal_in, point_sampler, nearest_uv, 0.0);
        //#if ssdo
        up.bounce = textureSampleLevel(bounce_in, point_sampler, nearest_uv, 0.0);
        //#endif
    }
    jbu_store(pixel, uv, n0, up);
}
