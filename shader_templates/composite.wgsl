// Composite: the lighting (see shade.wgsl) from the method's full-resolution
// outputs. The paper's separate pass, run after upsample.wgsl when the app
// also asks for the full-resolution occlusion or bounce, and at full
// resolution (scale 1), where there is nothing to upsample.
//#include common.wgsl
//#include shade.wgsl

const TILE_SIZE: u32 = 8u; //#param

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(8) var full_depth_tex: texture_2d<f32>;
@group(0) @binding(9) var full_normal_tex: texture_2d<f32>;
@group(0) @binding(12) var albedo_tex: texture_2d<f32>;
@group(0) @binding(6) var direct_tex: texture_2d<f32>;
//#if ssao
@group(0) @binding(4) var occlusion_tex: texture_2d<f32>;
//#endif
//#if ssdo
@group(0) @binding(4) var occlusion_tex: texture_2d<f32>;
@group(0) @binding(13) var bounce_tex: texture_2d<f32>;
//#endif
//#if ambient
@group(0) @binding(4) var occlusion_tex: texture_2d<f32>;
//#endif
@group(0) @binding(14) var lighting_out: texture_storage_2d<rgba16float, write>;

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = vec2<u32>(frame.full_size);
    if (id.x >= size.x || id.y >= size.y) {
        return;
    }
    let uv = (vec2<f32>(id.xy) + 0.5) / frame.full_size;
    let depth = textureSampleLevel(full_depth_tex, point_sampler, uv, 0.0).r;
    // The background's radiance is selected at the one store, not stored in
    // a branch of its own: llvmpipe runs both sides of a branch under a mask.
    let background = is_background(frame, depth);
    let n = decode_normal(textureSampleLevel(full_normal_tex, point_sampler, uv, 0.0).xyz);
    var occlusion = vec4<f32>(1.0);
    var bounce = vec4<f32>(0.0);
    //#if ssao
    occlusion = textureSampleLevel(occlusion_tex, point_sampler, uv, 0.0);
    //#endif
    //#if ssdo
    occlusion = textureSampleLevel(occlusion_tex, point_sampler, uv, 0.0);
    bounce = textureSampleLevel(bounce_tex, point_sampler, uv, 0.0);
    //#endif
    //#if ambient
    occlusion = textureSampleLevel(occlusion_tex, point_sampler, uv, 0.0);
    //#endif
    let surface = surface_radiance(uv, ambient_irradiance(n, occlusion, bounce));
    textureStore(lighting_out, id.xy, select(surface, background_radiance(uv), background));
}
