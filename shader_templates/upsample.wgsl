// Joint bilateral upsampling of the reduced-resolution result to full
// resolution (see jbu.wgsl), stored as the method's full-resolution outputs:
// the paper's separate pass, run when the app asks for the full-resolution
// occlusion or bounce. The lighting alone takes the fused resolve.wgsl.
//#include common.wgsl

//#if generic
//#include generic.wgsl
var<private> KERNEL: i32;
var<private> SCALE: u32;
//#else
const KERNEL: i32 = 3; //#param
const SCALE: u32 = 2u; //#param
//#endif
const TILE_SIZE: u32 = 8u; //#param

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
@group(0) @binding(2) var normal_tex: texture_2d<f32>;
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(4) var signal_in: texture_2d<f32>;
@group(0) @binding(8) var full_depth_tex: texture_2d<f32>;
@group(0) @binding(9) var full_normal_tex: texture_2d<f32>;
//#if ssao
@group(0) @binding(5) var signal_out: texture_storage_2d<r32float, write>;
//#else
@group(0) @binding(5) var signal_out: texture_storage_2d<rgba16float, write>;
@group(0) @binding(6) var bounce_in: texture_2d<f32>;
@group(0) @binding(7) var bounce_out: texture_storage_2d<rgba16float, write>;
//#endif

//#include jbu.wgsl

// One invocation per full-resolution pixel.
@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    //#if generic
    KERNEL = i32(generic.counts.z);
    SCALE = generic.counts.w;
    //#endif
    if (any(vec2<f32>(id.xy) >= frame.sizes.xy)) {
        return;
    }
    jbu_resolve_pixel(vec2<i32>(id.xy));
}

fn jbu_store(pixel: vec2<i32>, uv: vec2<f32>, n: vec3<f32>, up: Upsampled) {
    textureStore(signal_out, pixel, up.signal);
    //#if ssdo
    textureStore(bounce_out, pixel, up.bounce);
    //#endif
}

fn jbu_store_background(pixel: vec2<i32>, uv: vec2<f32>) {
    //#if ssao
    textureStore(signal_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 1.0));
    //#else
    textureStore(signal_out, pixel, vec4<f32>(0.0, 0.0, 0.0, 1.0));
    textureStore(bounce_out, pixel, vec4<f32>(0.0));
    //#endif
}
