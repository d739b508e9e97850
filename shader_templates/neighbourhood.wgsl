// What a bilateral kernel over the compute resolution reads, shared by the
// filter (bilateral.wgsl) and the joint bilateral upsampling (jbu.wgsl): the
// frame, the compute-resolution geometry, and the signal (with SSDO's
// separate layout, its bounce too). Bindings 5 and 7 are the includer's.
@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
@group(0) @binding(2) var normal_tex: texture_2d<f32>;
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(4) var signal_in: texture_2d<f32>;
//#if ssdo
@group(0) @binding(6) var bounce_in: texture_2d<f32>;
//#endif
