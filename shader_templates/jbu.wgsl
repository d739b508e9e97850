// Joint bilateral upsampling (Kopf et al. 2007) of the compute-resolution
// signals to full resolution, guided by the full-resolution depth and
// normals with the same geometry weights as the bilateral filter. Shared by
// upsample.wgsl (which stores the upsampled signals) and resolve.wgsl (which
// lights the pixels with them and stores only the lighting).
//
// One invocation resolves a quad: four full-resolution pixels that share
// their nearest compute-resolution texel c, so they share its KERNEL²
// neighbours. At SCALE 2 the quad is c's whole 2 × 2 block; at SCALE 4 one
// row of its 4 × 4 block (four invocations per texel). Each neighbour is
// fetched and linearised once for the four pixels, and the four weights are
// one vec4: no per-pixel array, which llvmpipe would keep in memory and
// reach with a gather per access. When every neighbour of a pixel is
// rejected (an isolated pixel) it takes c's value, never 0/0.
//
// The including template declares `frame`, `point_sampler`, `depth_tex`,
// `normal_tex` and `signal_in` (and `bounce_in` for ssdo) at the compute
// resolution, `full_depth_tex` and `full_normal_tex`, the constants KERNEL
// and SCALE, and what to do with each pixel:
// `fn jbu_store(pixel: vec2<i32>, uv: vec2<f32>, n: vec3<f32>, up: Upsampled)`
// and `fn jbu_store_background(pixel: vec2<i32>, uv: vec2<f32>)`.

struct Upsampled {
    signal: vec4<f32>,
    // SSDO's bounce; 0 for SSAO.
    bounce: vec4<f32>,
}

// Quads per compute-resolution texel: SCALE² / 4.
fn jbu_quads() -> u32 {
    return max(SCALE * SCALE / 4u, 1u);
}

// A signal of the quad's four pixels, channel by channel (lane i: pixel i).
struct Quad {
    r: vec4<f32>,
    g: vec4<f32>,
    b: vec4<f32>,
    a: vec4<f32>,
}

fn quad_add(q: Quad, w: vec4<f32>, v: vec4<f32>) -> Quad {
    //#if ssao
    // SSAO's signal is its r channel alone.
    return Quad(q.r + w * v.r, q.g, q.b, q.a);
    //#else
    return Quad(q.r + w * v.r, q.g + w * v.g, q.b + w * v.b, q.a + w * v.a);
    //#endif
}

fn quad_pixel(q: Quad, i: u32) -> vec4<f32> {
    //#if ssao
    return vec4<f32>(q.r[i], 0.0, 0.0, 1.0);
    //#else
    return vec4<f32>(q.r[i], q.g[i], q.b[i], q.a[i]);
    //#endif
}

// Pixel i of quad `quad` of texel c, in the texel's SCALE × SCALE block (row-major).
fn jbu_pixel(c: vec2<i32>, quad: u32, i: u32) -> vec2<i32> {
    let k = quad * 4u + i;
    return c * i32(SCALE) + vec2<i32>(i32(k % SCALE), i32(k / SCALE));
}

// Each of the quad's pixels: its view distance (0 for the background and off
// the frame), the depth weight's scale, its normal and uv.
struct QuadPixels {
    d0: vec4<f32>,
    depth_scale: vec4<f32>,
    nx: vec4<f32>,
    ny: vec4<f32>,
    nz: vec4<f32>,
    // q − pixel centre, in texels, for the neighbour at offset 0: x and y per lane.
    px: vec4<f32>,
    py: vec4<f32>,
}

fn jbu_quad_pixels(c: vec2<i32>, quad: u32) -> QuadPixels {
    var q = QuadPixels(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    let full_size = vec2<i32>(frame.sizes.xy);
    for (var i = 0u; i < 4u; i++) {
        let pixel = jbu_pixel(c, quad, i);
        // The texel centre relative to this pixel's centre, in texels.
        let place = vec2<f32>(c) - ((vec2<f32>(pixel) + 0.5) / f32(SCALE) - 0.5);
        q.px[i] = place.x;
        q.py[i] = place.y;
        if (all(pixel < full_size)) {
            let uv = (vec2<f32>(pixel) + 0.5) / frame.sizes.xy;
            let depth = textureSampleLevel(full_depth_tex, point_sampler, uv, 0.0).r;
            if (!is_background(frame, depth)) {
                let d = view_distance(frame, depth);
                let n = decode_normal(textureSampleLevel(full_normal_tex, point_sampler, uv, 0.0).xyz);
                q.d0[i] = d;
                q.depth_scale[i] = depth_scale(frame, d);
                q.nx[i] = n.x;
                q.ny[i] = n.y;
                q.nz[i] = n.z;
            }
        }
    }
    return q;
}

fn jbu_resolve_quad(c: vec2<i32>, quad: u32) {
    let px = jbu_quad_pixels(c, quad);
    let low_size = vec2<i32>(frame.sizes.zw);
    let half_kernel = KERNEL / 2;
    // log2 of the spatial Gaussian's factor per squared texel of distance.
    let spatial_log2 = -1.44269504 / (2.0 * 0.5 * 0.5 * f32(half_kernel * half_kernel + 1));
    let covered = px.d0 > vec4<f32>(0.0);
    var sum = Quad(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    var bounce_sum = sum;
    var weight_sum = vec4<f32>(0.0);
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
            // geometry_log2_weight (common.wgsl) for the four pixels at once.
            let rel = abs(vec4<f32>(q_distance) - px.d0) * px.depth_scale;
            let cosine = qn.x * px.nx + qn.y * px.ny + qn.z * px.nz;
            let geometry = -1.44269504 * rel * rel + frame.params.w * log2(max(cosine, vec4<f32>(0.0)));
            let ox = px.px + f32(dx);
            let oy = px.py + f32(dy);
            let log2_weight = (ox * ox + oy * oy) * spatial_log2 + geometry;
            let raw = exp2(log2_weight);
            let w = select(vec4<f32>(0.0), raw, covered & (raw == raw));
            sum = quad_add(sum, w, textureSampleLevel(signal_in, point_sampler, quv, 0.0));
            //#if ssdo
            bounce_sum = quad_add(bounce_sum, w, textureSampleLevel(bounce_in, point_sampler, quv, 0.0));
            //#endif
            weight_sum += w;
        }
    }

    let cuv = (vec2<f32>(c) + 0.5) / frame.sizes.zw;
    var nearest = Upsampled(textureSampleLevel(signal_in, point_sampler, cuv, 0.0), vec4<f32>(0.0));
    //#if ssdo
    nearest.bounce = textureSampleLevel(bounce_in, point_sampler, cuv, 0.0);
    //#endif
    let full_size = vec2<i32>(frame.sizes.xy);
    for (var i = 0u; i < 4u; i++) {
        let pixel = jbu_pixel(c, quad, i);
        if (any(pixel >= full_size)) {
            continue;
        }
        let uv = (vec2<f32>(pixel) + 0.5) / frame.sizes.xy;
        if (!covered[i]) {
            jbu_store_background(pixel, uv);
            continue;
        }
        var up = nearest;
        if (weight_sum[i] > 1.0e-6) {
            up = Upsampled(quad_pixel(sum, i) / weight_sum[i], quad_pixel(bounce_sum, i) / weight_sum[i]);
        }
        jbu_store(pixel, uv, vec3<f32>(px.nx[i], px.ny[i], px.nz[i]), up);
    }
}
