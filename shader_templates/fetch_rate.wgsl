// Texture fetch rate microbenchmark (`ssgi bench`): FETCHES point-sampled
// reads per invocation of a frame-sized texture, in the passes' two access
// patterns: coherent (a 9 × 9 neighbourhood, as the filter and upsampling
// read) and scattered (pseudo-random offsets within ±64 pixels, as the
// occlusion samples land). The `alu` variant does the same address
// arithmetic without the fetch; the difference of the two times is the
// fetch cost alone. The sum is stored so that no fetch can be optimised away.
//#include common.wgsl

const FETCHES: u32 = 32u; //#param
const SCATTERED: bool = false; //#param
const FETCH: bool = true; //#param
const TILE_SIZE: u32 = 8u; //#param

@group(0) @binding(0) var source: texture_2d<f32>;
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(1) var sum_out: texture_storage_2d<r32float, write>;

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(source);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let texel = 1.0 / vec2<f32>(size);
    var state = hash_u32(id.x ^ hash_u32(id.y));
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < FETCHES; i++) {
        var offset: vec2<i32>;
        if (SCATTERED) {
            state = state * 747796405u + 2891336453u;
            offset = vec2<i32>(i32(state >> 25u), i32((state >> 18u) & 127u)) - 64;
        } else {
            offset = vec2<i32>(i32(i % 9u), i32((i / 9u) % 9u)) - 4;
        }
        let uv = (vec2<f32>(vec2<i32>(id.xy) + offset) + 0.5) * texel;
        if (FETCH) {
            sum += textureSampleLevel(source, point_sampler, uv, 0.0);
        } else {
            sum += vec4<f32>(uv, uv);
        }
    }
    textureStore(sum_out, id.xy, sum);
}
