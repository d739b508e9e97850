// Joint bilateral upsampling (Kopf et al. 2007) of the compute-resolution
// signals to full resolution, guided by the full-resolution depth and
// normals with the same geometry weights as the bilateral filter. Shared by
// upsample.wgsl (which stores the upsampled signals) and resolve.wgsl (which
// lights the pixels with them and stores only the lighting).
//
// One invocation per compute-resolution texel c resolves the SCALE × SCALE
// block of full-resolution pixels whose nearest texel is c. They share c's
// KERNEL² neighbours, so each neighbour is fetched (and its depth
// linearised) once for SCALE² pixels; and a pixel's spatial weights depend
// only on its place in the block, so with SCALE and KERNEL baked in they are
// constants once the loops unroll. When every neighbour of a pixel is
// rejected (an isolated pixel) it takes c's value, never 0/0.
//
// The including template declares `frame`, `point_sampler`, `depth_tex`,
// `normal_tex` and `signal_in` (and `bounce_in` for ssdo) at the compute
// resolution, `full_depth_tex` and `full_normal_tex`, the constants KERNEL
// and SCALE, and what to do with each pixel:
// `fn jbu_store(pixel: vec2<i32>, uv: vec2<f32>, n: vec3<f32>, up: Upsampled)`
// and `fn jbu_store_background(pixel: vec2<i32>, uv: vec2<f32>)`.

// Pixels in the largest block (SCALE 4).
const JBU_BLOCK: u32 = 16u;

struct Upsampled {
    signal: vec4<f32>,
    // SSDO's bounce; 0 for SSAO.
    bounce: vec4<f32>,
}

// Pixel `i` (row-major) of the block of texel c.
fn jbu_pixel(c: vec2<i32>, i: u32) -> vec2<i32> {
    return c * i32(SCALE) + vec2<i32>(i32(i % SCALE), i32(i / SCALE));
}

fn jbu_resolve_block(c: vec2<i32>) {
    let full_size = vec2<i32>(frame.sizes.xy);
    let low_size = vec2<i32>(frame.sizes.zw);
    let pixels = min(SCALE * SCALE, JBU_BLOCK);
    // The block's pixels: view distance (0 for the background and off the
    // frame) and normal.
    var d0: array<f32, 16>;
    var scale0: array<f32, 16>;
    var n0: array<vec3<f32>, 16>;
    var sum: array<vec4<f32>, 16>;
    var bounce_sum: array<vec4<f32>, 16>;
    var weight_sum: array<f32, 16>;
    for (var i = 0u; i < pixels; i++) {
        let pixel = jbu_pixel(c, i);
        d0[i] = 0.0;
        scale0[i] = 0.0;
        n0[i] = vec3<f32>(0.0);
        sum[i] = vec4<f32>(0.0);
        bounce_sum[i] = vec4<f32>(0.0);
        weight_sum[i] = 0.0;
        if (all(pixel < full_size)) {
            let uv = (vec2<f32>(pixel) + 0.5) / frame.sizes.xy;
            let depth = textureSampleLevel(full_depth_tex, point_sampler, uv, 0.0).r;
            if (!is_background(frame, depth)) {
                d0[i] = view_distance(frame, depth);
                scale0[i] = depth_scale(frame, d0[i]);
                n0[i] = decode_normal(textureSampleLevel(full_normal_tex, point_sampler, uv, 0.0).xyz);
            }
        }
    }

    let half_kernel = KERNEL / 2;
    // log2 of the spatial Gaussian's factor per squared texel of distance.
    let spatial_log2 = -1.44269504 / (2.0 * 0.5 * 0.5 * f32(half_kernel * half_kernel + 1));
    for (var dy = -half_kernel; dy <= half_kernel; dy++) {
        for (var dx = -half_kernel; dx <= half_kernel; dx++) {
            let q = c + vec2<i32>(dx, dy);
            if (any(q < vec2<i32>(0)) || any(q >= low_size)) {
                continue;
            }
            let quv = (vec2<f32>(q) + 0.5) / frame.sizes.zw;
            let qd = textureSampleLevel(depth_tex, point_sampler, quv, 0.0).r;
            if (is_background(frame, qd)) {
                continue;
            }
            let q_distance = view_distance(frame, qd);
            let qn = decode_normal(textureSampleLevel(normal_tex, point_sampler, quv, 0.0).xyz);
            let signal = textureSampleLevel(signal_in, point_sampler, quv, 0.0);
            //#if ssdo
            let bounce = textureSampleLevel(bounce_in, point_sampler, quv, 0.0);
            //#endif
            for (var i = 0u; i < pixels; i++) {
                // q relative to the pixel's centre, in texels.
                let place = (vec2<f32>(vec2<u32>(i % SCALE, i / SCALE)) + 0.5) / f32(SCALE) - 0.5;
                let offset = vec2<f32>(vec2<i32>(dx, dy)) - place;
                let geometry = geometry_log2_weight_scaled(frame, d0[i], scale0[i], n0[i], q_distance, qn);
                let w = select(0.0, bilateral_weight(dot(offset, offset) * spatial_log2 + geometry), d0[i] > 0.0);
                sum[i] += w * signal;
                //#if ssdo
                bounce_sum[i] += w * bounce;
                //#endif
                weight_sum[i] += w;
            }
        }
    }

    let cuv = (vec2<f32>(c) + 0.5) / frame.sizes.zw;
    var nearest = Upsampled(textureSampleLevel(signal_in, point_sampler, cuv, 0.0), vec4<f32>(0.0));
    //#if ssdo
    nearest.bounce = textureSampleLevel(bounce_in, point_sampler, cuv, 0.0);
    //#endif
    for (var i = 0u; i < pixels; i++) {
        let pixel = jbu_pixel(c, i);
        if (any(pixel >= full_size)) {
            continue;
        }
        let uv = (vec2<f32>(pixel) + 0.5) / frame.sizes.xy;
        if (!(d0[i] > 0.0)) {
            jbu_store_background(pixel, uv);
            continue;
        }
        var up = nearest;
        if (weight_sum[i] > 1.0e-6) {
            up = Upsampled(sum[i] / weight_sum[i], bounce_sum[i] / weight_sum[i]);
        }
        jbu_store(pixel, uv, n0[i], up);
    }
}
