// The first lines of the occlusion passes' entry point (inlined into `main`
// of ssao.wgsl and ssdo.wgsl, after `wg`, `groups` and `local`): this
// invocation's `pixel` from its workgroup's tile-list entry, its `uv` and
// hardware `depth` at the compute resolution, and `seed`, the texel whose
// rotation its samples take (its own). Invocations past the end of
// the list, or past the frame's edge in a border tile, return.
    //#if generic
    SAMPLE_COUNT = generic.sample_count;
    //#endif
    let slot = wg.y * groups.x + wg.x;
    if (slot >= tile_list.count) {
        return;
    }
    let pixel = tile_origin(tile_list.tiles[slot], TILE_SIZE) + local.xy;
    let size = vec2<u32>(frame.compute_size);
    if (pixel.x >= size.x || pixel.y >= size.y) {
        return;
    }
    let uv = (vec2<f32>(pixel) + 0.5) / frame.compute_size;
    let depth = textureSampleLevel(depth_tex, point_sampler, uv, 0.0).r;
    let seed = pixel;
