// The standalone joint bilateral upsampling passes' entry point, shared by
// upsample.wgsl (which stores the upsampled signals) and resolve.wgsl (which
// lights the pixel with them and stores only the lighting): one invocation
// per full-resolution pixel, reading its depth and normal and upsampling
// with jbu_kernel.wgsl. Each includer declares its outputs and what to do
// with a pixel:
// `fn jbu_store(pixel: vec2<i32>, uv: vec2<f32>, n: vec3<f32>, up: Upsampled,
// background: bool)`, which stores the background's values where
// `background` is set: one store per output, not a branch with stores of
// its own (llvmpipe runs both sides of a branch under a mask).
//#include jbu_kernel.wgsl

const TILE_SIZE: u32 = 8u; //#param

@group(0) @binding(8) var full_depth_tex: texture_2d<f32>;
@group(0) @binding(9) var full_normal_tex: texture_2d<f32>;

// One invocation per full-resolution pixel.
@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    //#if generic
    KERNEL = i32(generic.upsample_kernel);
    SCALE = generic.scale;
    //#endif
    if (any(vec2<f32>(id.xy) >= frame.full_size)) {
        return;
    }
    jbu_resolve_pixel(vec2<i32>(id.xy));
}

fn jbu_resolve_pixel(pixel: vec2<i32>) {
    let uv = (vec2<f32>(pixel) + 0.5) / frame.full_size;
    let depth = textureSampleLevel(full_depth_tex, point_sampler, uv, 0.0).r;
    let background = is_background(frame, depth);
    let n0 = decode_normal(textureSampleLevel(full_normal_tex, point_sampler, uv, 0.0).xyz);
    // The kernel's loop stays behind the branch: a group of background
    // pixels alone leaves it at once.
    var up: Upsampled;
    if (!background) {
        up = jbu_upsample(pixel, depth, n0);
    }
    jbu_store(pixel, uv, n0, up, background);
}
