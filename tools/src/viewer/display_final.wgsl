// The viewer's pass to the window for the final image: the app's lighting
// (tools/src/lighting/lighting.wgsl) with ssgi's in-app resolve, tone-mapped
// in the same pass, so the frame has no full-resolution pass of ssgi's.

@group(2) @binding(0) var<uniform> view: View;

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    var c = tonemap(app_radiance(vec2<u32>(position.xy)).rgb, view.exposure);
    if view.srgb_target == 1u {
        c = linear(c);
    }
    return vec4<f32>(c, 1.0);
}
