// Tile classification (FidelityFX SSSR's classify-tiles / prepare-indirect-
// args pattern). `main` gives each tile a sample-count level from the
// importance map and appends it to that level's tile list with atomicAdd;
// `write_args` then turns each list's length into indirect dispatch
// arguments. Lists live in one buffer, LIST_STRIDE words apart, each laid
// out as a TileList (length, then entries).
//#include common.wgsl

const LEVELS: u32 = 5u; //#param

struct ClassifyUniforms {
    // Importance thresholds: a tile whose importance is at least
    // thresholds[i / 4][i % 4] gets level i + 1 or higher.
    thresholds: array<vec4<f32>, 2>,
    // x, y: tiles across and down; z: words between two lists.
    tiles: vec4<u32>,
}

@group(0) @binding(15) var<uniform> classify_params: ClassifyUniforms;
@group(0) @binding(16) var importance_tex: texture_2d<f32>;
@group(0) @binding(17) var<storage, read_write> tile_lists: array<atomic<u32>>;
@group(0) @binding(18) var<storage, read_write> dispatch_args: array<u32>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let tiles = classify_params.tiles.xy;
    if (id.x >= tiles.x || id.y >= tiles.y) {
        return;
    }
    let importance = textureLoad(importance_tex, id.xy, 0).r;
    var level = 0u;
    for (var i = 0u; i + 1u < LEVELS; i++) {
        if (importance >= classify_params.thresholds[i / 4u][i % 4u]) {
            level = i + 1u;
        }
    }
    let base = level * classify_params.tiles.z;
    let slot = atomicAdd(&tile_lists[base], 1u);
    atomicStore(&tile_lists[base + 1u + slot], id.x | (id.y << 16u));
}

// One invocation per level: x × y workgroups cover the list, x ≤ 65535.
@compute @workgroup_size(LEVELS, 1, 1)
fn write_args(@builtin(local_invocation_id) id: vec3<u32>) {
    let count = atomicLoad(&tile_lists[id.x * classify_params.tiles.z]);
    let x = min(count, 65535u);
    let y = select((count + 65534u) / 65535u, 1u, count == 0u);
    dispatch_args[id.x * 3u] = select(x, 0u, count == 0u);
    dispatch_args[id.x * 3u + 1u] = y;
    dispatch_args[id.x * 3u + 2u] = 1u;
}
