// The fused full-resolution resolve: joint bilateral upsampling of the
// compute-resolution signals (jbu.wgsl) straight into the composite's
// lighting (shade.wgsl), in one pass that writes only the lighting. Run when
// the app asks for the lit composite alone (`Outputs::LIGHTING`): the
// full-resolution occlusion and bounce are never stored nor read again.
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
//#if ssdo
@group(0) @binding(6) var bounce_in: texture_2d<f32>;
//#endif
@group(0) @binding(8) var full_depth_tex: texture_2d<f32>;
@group(0) @binding(9) var full_normal_tex: texture_2d<f32>;
@group(0) @binding(10) var albedo_tex: texture_2d<f32>;
@group(0) @binding(11) var direct_tex: texture_2d<f32>;
@group(0) @binding(14) var lighting_out: texture_storage_2d<rgba16float, write>;

//#include jbu.wgsl
//#include shade.wgsl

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
    textureStore(lighting_out, pixel, surface_radiance(uv, ambient_irradiance(n, up.signal, up.bounce)));
}

fn jbu_store_background(pixel: vec2<i32>, uv: vec2<f32>) {
    textureStore(lighting_out, pixel, background_radiance(uv));
}
