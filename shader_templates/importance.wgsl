// The paper's preprocessing step: a low-resolution importance map, one value
// per tile, from the gradient of normals and of depth. Where normals and
// depth change, occluders are likely, so the tile earns more samples.
// The depth gradient is relative to the view distance, so the map does not
// depend on the scene's units.
//#include common.wgsl

const TILE_SIZE: u32 = 8u; //#param

struct ImportanceUniforms {
    // x: weight of the normal gradient, y: weight of the relative depth gradient.
    weights: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
@group(0) @binding(2) var normal_tex: texture_2d<f32>;
@group(0) @binding(15) var<uniform> importance_params: ImportanceUniforms;
@group(0) @binding(16) var importance_out: texture_storage_2d<r32float, write>;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.sizes.zw);
    let tiles = (size + TILE_SIZE - 1u) / TILE_SIZE;
    if (id.x >= tiles.x || id.y >= tiles.y) {
        return;
    }
    let origin = id.xy * TILE_SIZE;
    var normal_gradient = 0.0;
    var depth_gradient = 0.0;
    for (var y = 0u; y < TILE_SIZE; y++) {
        for (var x = 0u; x < TILE_SIZE; x++) {
            let p = min(origin + vec2<u32>(x, y), size - 1u);
            let px = min(p + vec2<u32>(1u, 0u), size - 1u);
            let py = min(p + vec2<u32>(0u, 1u), size - 1u);
            let d = textureLoad(depth_tex, p, 0).r;
            let dx = textureLoad(depth_tex, px, 0).r;
            let dy = textureLoad(depth_tex, py, 0).r;
            if (is_background(frame, d) || is_background(frame, dx) || is_background(frame, dy)) {
                continue;
            }
            let v = view_distance(frame, d);
            let rel = (abs(view_distance(frame, dx) - v) + abs(view_distance(frame, dy) - v)) / v;
            let n = decode_normal(textureLoad(normal_tex, p, 0).xyz);
            let nx = decode_normal(textureLoad(normal_tex, px, 0).xyz);
            let ny = decode_normal(textureLoad(normal_tex, py, 0).xyz);
            normal_gradient = max(normal_gradient, length(nx - n) + length(ny - n));
            depth_gradient = max(depth_gradient, rel);
        }
    }
    let importance = clamp(
        importance_params.weights.x * normal_gradient + importance_params.weights.y * depth_gradient,
        0.0,
        1.0,
    );
    textureStore(importance_out, id.xy, vec4<f32>(importance, 0.0, 0.0, 1.0));
}
