// Tile classification (FidelityFX SSSR's classify-tiles / prepare-indirect-
// args pattern), in three entry points:
// - `build_levels` turns the importance histogram into a table bin → level
//   that meets the budget (a single invocation);
// - `main` gives each tile its level and appends it to that level's tile list
//   with atomicAdd;
// - `write_args` turns each list's length into indirect dispatch arguments.
// Lists live in one buffer, `adaptive.list_stride` words apart, each laid out as
// a TileList (length, then entries).
//#include common.wgsl

// Levels (sample counts) are a runtime value, adaptive.levels: the
// configuration picks them from the generated counts.
const MAX_LEVELS: u32 = 8u; //#param

@group(0) @binding(15) var<uniform> adaptive: AdaptiveUniforms;
@group(0) @binding(16) var importance_tex: texture_2d<f32>;
@group(0) @binding(17) var<storage, read_write> tile_lists: array<atomic<u32>>;
@group(0) @binding(18) var<storage, read_write> dispatch_args: array<u32>;
@group(0) @binding(19) var<storage, read_write> histogram: array<atomic<u32>>;
@group(0) @binding(20) var<storage, read_write> level_table: array<u32>;

fn level_count(level: u32) -> f32 {
    return f32(adaptive.counts[level / 4u][level % 4u]);
}

// Level of a bin for importance scale s: linear in importance, capped.
fn bin_level(bin: u32, s: f32) -> u32 {
    let levels = adaptive.levels;
    let center = (f32(bin) + 0.5) / f32(HISTOGRAM_BINS);
    return min(u32(floor(s * center * f32(levels))), levels - 1u);
}

// The largest scale s whose mean count over the histogram stays within the
// budget (bisection; the mean only grows with s). The CPU reference
// (`ssgi::reference::level_table`) runs the same steps.
@compute @workgroup_size(1, 1, 1)
fn build_levels() {
    var total = 0.0;
    for (var b = 0u; b < HISTOGRAM_BINS; b++) {
        total += f32(atomicLoad(&histogram[b]));
    }
    var lo = 0.0;
    var hi = 1.0e6;
    for (var step = 0u; step < 48u; step++) {
        let mid = 0.5 * (lo + hi);
        var sum = 0.0;
        for (var b = 0u; b < HISTOGRAM_BINS; b++) {
            sum += f32(atomicLoad(&histogram[b])) * level_count(bin_level(b, mid));
        }
        if (sum <= adaptive.budget * total) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    for (var b = 0u; b < HISTOGRAM_BINS; b++) {
        level_table[b] = bin_level(b, lo);
    }
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let tiles = adaptive.tiles;
    if (id.x >= tiles.x || id.y >= tiles.y) {
        return;
    }
    let importance = textureLoad(importance_tex, id.xy, 0).r;
    // Tiles without geometry go to the cheapest list: their pixels only
    // write the background value.
    let level = select(level_table[importance_bin(importance)], 0u, importance < 0.0);
    let base = level * adaptive.list_stride;
    let slot = atomicAdd(&tile_lists[base], 1u);
    atomicStore(&tile_lists[base + 1u + slot], id.x | (id.y << 16u));
}

// One invocation per level: x × y workgroups cover the list, x ≤ 65535.
@compute @workgroup_size(MAX_LEVELS, 1, 1)
fn write_args(@builtin(local_invocation_id) id: vec3<u32>) {
    if (id.x >= adaptive.levels) {
        return;
    }
    let count = atomicLoad(&tile_lists[id.x * adaptive.list_stride]);
    let y = (count + 65534u) / 65535u;
    dispatch_args[id.x * 3u] = min(count, 65535u);
    dispatch_args[id.x * 3u + 1u] = y;
    dispatch_args[id.x * 3u + 2u] = 1u;
}
