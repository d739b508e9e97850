// The fused full-resolution resolve: joint bilateral upsampling of the
// compute-resolution signals (jbu.wgsl) straight into the composite's
// lighting (shade.wgsl), in one pass that writes only the lighting. Run when
// the app asks for the lit composite alone (`Outputs::LIGHTING`): the
// full-resolution occlusion and bounce are never stored nor read again.
//#include jbu.wgsl
//#include shade.wgsl

@group(0) @binding(10) var albedo_tex: texture_2d<f32>;
@group(0) @binding(11) var direct_tex: texture_2d<f32>;
@group(0) @binding(14) var lighting_out: texture_storage_2d<rgba16float, write>;

fn jbu_store(pixel: vec2<i32>, uv: vec2<f32>, n: vec3<f32>, up: Upsampled, background: bool) {
    let surface = surface_radiance(uv, ambient_irradiance(n, up.signal, up.bounce));
    textureStore(lighting_out, pixel, select(surface, background_radiance(uv), background));
}
