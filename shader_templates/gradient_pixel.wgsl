// The first lines of the occlusion passes' entry point with `gradient`
// (in place of tile_pixel.wgsl; see gradient.wgsl): this invocation's
// `stratum`, its centre `pixel`, `uv` and hardware `depth`, the `seed`
// texel whose rotation the previous frame's samples took, and `previous`,
// the value the previous frame computed there. Where the previous frame did
// not see the point, λ is 0 and the invocation returns.
    SAMPLE_COUNT = generic.sample_count;
    let size = vec2<u32>(frame.compute_size);
    let stratum = wg.xy * TILE_SIZE + local.xy;
    if (any(stratum * STRATUM >= size)) {
        return;
    }
    let pixel = min(stratum * STRATUM + STRATUM / 2u, size - 1u);
    let uv = (vec2<f32>(pixel) + 0.5) / frame.compute_size;
    let depth = textureSampleLevel(depth_tex, point_sampler, uv, 0.0).r;
    let found = previous_texel(uv, depth);
    if (found.z == 0u) {
        textureStore(gradient_out, stratum, vec4<f32>(0.0));
        return;
    }
    let seed = found.xy;
    let previous = textureSampleLevel(signal_previous, point_sampler, (vec2<f32>(seed) + 0.5) / frame.compute_size, 0.0);
