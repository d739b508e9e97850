// The paper's preprocessing step: a low-resolution importance map, one value
// per tile: the mean gradient of normals and of depth over its pixels. Where normals and
// depth change, occluders are likely, so the tile earns more samples.
// The depth gradient is relative to the view distance, so the map does not
// depend on the scene's units.
//#include common.wgsl

const TILE_SIZE: u32 = 8u; //#param

// Tiles that show no geometry get importance -1: they need no samples and
// stay out of the histogram, so the budget is spent where there is geometry.

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
@group(0) @binding(2) var normal_tex: texture_2d<f32>;
@group(0) @binding(15) var<uniform> adaptive: AdaptiveUniforms;
@group(0) @binding(16) var importance_out: texture_storage_2d<r32float, write>;
@group(0) @binding(19) var<storage, read_write> histogram: array<atomic<u32>>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.compute_size);
    let tiles = (size + TILE_SIZE - 1u) / TILE_SIZE;
    if (id.x >= tiles.x || id.y >= tiles.y) {
        return;
    }
    let origin = id.xy * TILE_SIZE;
    var normal_gradient = 0.0;
    var depth_gradient = 0.0;
    var covered = false;
    var pairs = 0.0;
    for (var y = 0u; y < TILE_SIZE; y++) {
        for (var x = 0u; x < TILE_SIZE; x++) {
            let p = min(origin + vec2<u32>(x, y), size - 1u);
            let px = min(p + vec2<u32>(1u, 0u), size - 1u);
            let py = min(p + vec2<u32>(0u, 1u), size - 1u);
            let d = textureLoad(depth_tex, p, 0).r;
            let dx = textureLoad(depth_tex, px, 0).r;
            let dy = textureLoad(depth_tex, py, 0).r;
            if (is_background(frame, d)) {
                continue;
            }
            covered = true;
            if (is_background(frame, dx) || is_background(frame, dy)) {
                continue;
            }
            let v = view_distance(frame, d);
            let rel = (abs(view_distance(frame, dx) - v) + abs(view_distance(frame, dy) - v)) / v;
            let n = decode_normal(textureLoad(normal_tex, p, 0).xyz);
            let nx = decode_normal(textureLoad(normal_tex, px, 0).xyz);
            let ny = decode_normal(textureLoad(normal_tex, py, 0).xyz);
            normal_gradient += length(nx - n) + length(ny - n);
            depth_gradient += rel;
            pairs += 1.0;
        }
    }
    if (!covered) {
        textureStore(importance_out, id.xy, vec4<f32>(-1.0, 0.0, 0.0, 1.0));
        return;
    }
    let inv = 1.0 / max(pairs, 1.0);
    let weighted = inv * (adaptive.normal_weight * normal_gradient + adaptive.depth_weight * depth_gradient);
    let importance = select(1.0, clamp(weighted, 0.0, 1.0), weighted == weighted);
    textureStore(importance_out, id.xy, vec4<f32>(importance, 0.0, 0.0, 1.0));
    atomicAdd(&histogram[importance_bin(importance)], 1u);
}
