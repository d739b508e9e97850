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

fn jbu_store(pixel: vec2<i32>, uv: vec2<f32>, n: vec3<f32>, up: Upsampled) {
    textureStore(signal_out, pixel, up.signal);
    //#if ssdo
    textureStore(bounce_out, pixel, up.bounce);
    //#if bent
    textureStore(bent_out, pixel, up.bent);
    //#endif
    //#endif
}

fn jbu_store_background(pixel: vec2<i32>, uv: vec2<f32>) {
    // Visibility 1; a bent normal of 0.
    //#if ssao
    textureStore(signal_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 1.0));
    //#endif
    //#if packed
    textureStore(signal_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 0.0));
    //#endif
    //#if ssdo
    textureStore(signal_out, pixel, vec4<f32>(0.0, 0.0, 0.0, 1.0));
    textureStore(bounce_out, pixel, vec4<f32>(0.0));
    //#if bent
    textureStore(bent_out, pixel, vec4<f32>(1.0, 0.0, 0.0, 0.0));
    //#endif
    //#endif
}
