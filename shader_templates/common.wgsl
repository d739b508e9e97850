// Shared by every screen-space pass: the uniforms, depth linearisation, the
// environment light, hashing, the bilateral weights and tile lists.
//#include uniforms.wgsl

// Linear view distance from a hardware depth value (perspective projections).
fn view_distance(frame: FrameUniforms, depth: f32) -> f32 {
    return 1.0 / (frame.depth_linearization.x * depth + frame.depth_linearization.y);
}

// The hardware depth at linear view distance `d` (view_distance's inverse).
fn depth_at_distance(frame: FrameUniforms, d: f32) -> f32 {
    return (1.0 / d - frame.depth_linearization.y) / frame.depth_linearization.x;
}

// A pixel belongs to the background when its depth is the far-plane value,
// or is not a number the passes can use.
fn is_background(frame: FrameUniforms, depth: f32) -> bool {
    let d = view_distance(frame, depth);
    return depth == frame.background_depth || !(d > 0.0) || !(d < 3.0e38);
}

// World position of the pixel centre `uv` (0..1, y down) at hardware `depth`.
fn world_position(frame: FrameUniforms, uv: vec2<f32>, depth: f32) -> vec3<f32> {
    let ndc = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, depth, 1.0);
    let p = frame.inv_view_proj * ndc;
    return p.xyz / p.w;
}

// Normals arrive in [-1, 1] world space; zero or non-finite ones become the
// direction back to the camera's axis so that every later step stays defined.
fn decode_normal(raw: vec3<f32>) -> vec3<f32> {
    let len2 = dot(raw, raw);
    if (!(len2 > 1.0e-12) || !(len2 < 1.0e30)) {
        return vec3<f32>(0.0, 1.0, 0.0);
    }
    return raw * inverseSqrt(len2);
}

// Irradiance of the sky/ground environment on a surface of normal n,
// unoccluded: the closed form of ∫ L(ω) max(n·ω, 0) dω for
// L(ω) = a + b (ω·up), a = (sky + ground) / 2, b = (sky − ground) / 2.
fn environment_irradiance(frame: FrameUniforms, n: vec3<f32>) -> vec3<f32> {
    let a = 0.5 * (frame.sky.rgb + frame.ground.rgb);
    let b = 0.5 * (frame.sky.rgb - frame.ground.rgb);
    return 3.14159265 * a + 2.09439510 * b * dot(n, frame.up.xyz);
}

// Radiance of the environment seen along direction w.
fn environment_radiance(frame: FrameUniforms, w: vec3<f32>) -> vec3<f32> {
    let t = clamp(0.5 + 0.5 * dot(w, frame.up.xyz), 0.0, 1.0);
    return mix(frame.ground.rgb, frame.sky.rgb, t);
}

// Where sample point s lands on screen: xy its uv, z its view distance,
// w 1 when a visible surface there can occlude it. Off screen is unknown and
// counted as open; so is the pixel's own texel, where only the surface itself
// can be (no self-occlusion, and a radius far below a pixel gives exactly no
// occlusion).
fn project_sample(frame: FrameUniforms, s: vec3<f32>, pixel: vec2<u32>) -> vec4<f32> {
    return project_clip(frame, frame.view_proj * vec4<f32>(s, 1.0), pixel);
}

// project_sample of the point whose clip-space position is `clip`.
fn project_clip(frame: FrameUniforms, clip: vec4<f32>, pixel: vec2<u32>) -> vec4<f32> {
    if (!(clip.w > 0.0)) {
        return vec4<f32>(0.0);
    }
    let ndc = clip.xy / clip.w;
    let uv = vec2<f32>(0.5 + 0.5 * ndc.x, 0.5 - 0.5 * ndc.y);
    if (!(all(uv >= vec2<f32>(0.0)) && all(uv <= vec2<f32>(1.0))) || all(vec2<u32>(uv * frame.compute_size) == pixel)) {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(uv, clip.w, 1.0);
}

// Occlusion weight of a sample `delta` behind the visible surface: 0 within
// the bias (or NaN), fading out for occluders farther than the radius.
fn occlusion_weight(delta: f32, radius: f32, bias: f32) -> f32 {
    if (!(delta > bias)) {
        return 0.0;
    }
    return smoothstep(0.0, 1.0, radius / delta);
}

// Integer hash (PCG output permutation); the CPU reference uses the same one.
fn hash_u32(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// Per-pixel rotation angle about the normal, in [0, 2π).
fn pixel_rotation(pixel: vec2<u32>) -> f32 {
    let h = hash_u32(pixel.x ^ hash_u32(pixel.y));
    return f32(h >> 8u) * (6.28318531 / 16777216.0);
}

// Orthonormal basis around n (Duff et al. 2017, branchless).
fn tangent_frame(n: vec3<f32>) -> mat3x3<f32> {
    let s = select(-1.0, 1.0, n.z >= 0.0);
    let a = -1.0 / (s + n.z);
    let b = n.x * n.y * a;
    let t = vec3<f32>(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
    let bt = vec3<f32>(b, s + n.y * n.y * a, -n.y);
    return mat3x3<f32>(t, bt, n);
}

// 1 / (depth sigma · d_center): the centre's factor of `geometry_log2_weight`,
// computed once for all the neighbours weighed against that centre.
fn depth_scale(frame: FrameUniforms, d_center: f32) -> f32 {
    return 1.0 / (frame.depth_sigma * d_center);
}

// log2 of the bilateral weight of a neighbour: depth similarity relative to
// the view distance (so it does not depend on scene units) times normal
// similarity, exp(−rel²) · max(n·n₀, 0)^p. Callers add their spatial term's
// log2 and take one exp2 (`bilateral_weight`): one exp2 and one log2 a
// neighbour, where exp · pow · exp costs three exp2 and a log2.
fn geometry_log2_weight(
    frame: FrameUniforms,
    d_center: f32,
    depth_scale: f32,
    n_center: vec3<f32>,
    d: f32,
    n: vec3<f32>,
) -> f32 {
    let rel = abs(d - d_center) * depth_scale;
    return -1.44269504 * rel * rel + frame.normal_power * log2(max(dot(n, n_center), 0.0));
}

// The weight whose log2 is `log2_weight`; 0 where that is NaN.
fn bilateral_weight(log2_weight: f32) -> f32 {
    let w = exp2(log2_weight);
    return select(0.0, w, w == w);
}

// A tile list: its length, then one entry per tile, x in the low 16 bits and
// y in the high 16 bits, in tiles. The occlusion passes run one workgroup per
// entry; a uniform frame binds the list of every tile, the adaptive path one
// list per sample count.
struct TileList {
    count: u32,
    tiles: array<u32>,
}

// First pixel of an encoded tile-list entry.
fn tile_origin(tile: u32, tile_size: u32) -> vec2<u32> {
    return vec2<u32>(tile & 0xffffu, tile >> 16u) * tile_size;
}


// Bins of the importance histogram the budget is met from.
const HISTOGRAM_BINS: u32 = 64u; //#param

fn importance_bin(importance: f32) -> u32 {
    return min(u32(max(importance, 0.0) * f32(HISTOGRAM_BINS)), HISTOGRAM_BINS - 1u);
}

//#if bent
// SSDO's bent normal at a reduced scale, between its passes (the occlusion
// pass, the filter and the upsampling): a vector `b` kept as its component c
// along its texel's normal `n` and its tangential part t (r c, gba t). The
// filter and the upsampling average each neighbour's bent normal moved onto
// their own pixel's normal n0 (onto_normal in neighbourhood.wgsl), which in
// this form is t + n0 c: a plain weighted sum of the texels, recombined once
// a pixel (`from_tangent`), not a move at every neighbour. The visibility is
// the signal's (SSDO's environment term's a); at full resolution, and for
// SSAO, the bent normal is stored as the output is (r the visibility).
fn tangent_bent(b: vec3<f32>, n: vec3<f32>) -> vec4<f32> {
    let c = dot(b, n);
    return vec4<f32>(c, b - n * c);
}

fn from_tangent(t: vec4<f32>, n0: vec3<f32>) -> vec3<f32> {
    return t.gba + n0 * t.r;
}
//#endif
