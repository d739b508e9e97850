// Joint bilateral upsampling of the reduced-resolution result (jbu.wgsl),
// stored as the method's full-resolution outputs: the paper's separate pass,
// run when the app asks for the full-resolution occlusion or bounce. The
// lighting alone takes the fused resolve.wgsl.
//#include jbu.wgsl

//#if ssao
@group(0) @binding(5) var signal_out: texture_storage_2d<r32float, write>;
//#else
@group(0) @binding(5) var signal_out: texture_storage_2d<rgba16float, write>;
//#endif
//#if ssdo
@group(0) @binding(7) var bounce_out: texture_storage_2d<rgba16float, write>;
//#if bent
@group(0) @binding(21) var bent_out: texture_storage_2d<rgba16float, write>;
//#endif
//#endif

fn jbu_store(pixel: vec2<i32>, uv: vec2<f32>, n: vec3<f32>, up: Upsampled, background: bool) {
    // The background: visibility 1, no bounce, a bent normal of 0.
    //#if ssao
    textureStore(signal_out, pixel, select(up.signal, vec4<f32>(1.0, 0.0, 0.0, 1.0), background));
    //#endif
    //#if packed
    textureStore(signal_out, pixel, select(up.signal, vec4<f32>(1.0, 0.0, 0.0, 0.0), background));
    //#endif
    //#if ssdo
    textureStore(signal_out, pixel, select(up.signal, vec4<f32>(0.0, 0.0, 0.0, 1.0), background));
    textureStore(bounce_out, pixel, select(up.bounce, vec4<f32>(0.0), background));
    //#if bent
    textureStore(bent_out, pixel, select(up.bent, vec4<f32>(1.0, 0.0, 0.0, 0.0), background));
    //#endif
    //#endif
}
