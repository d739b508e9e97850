// What a bilateral kernel over the compute resolution reads, shared by the
// filter (bilateral.wgsl) and the joint bilateral upsampling (jbu.wgsl): the
// frame, the compute-resolution geometry, and the signal (with SSDO's
// separate layout, its bounce too; with `bent` and SSDO, the bent normal as
// a third signal). Bindings 5, 7 and 21 are the includer's.
@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
@group(0) @binding(2) var normal_tex: texture_2d<f32>;
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(4) var signal_in: texture_2d<f32>;
//#if ssdo
@group(0) @binding(6) var bounce_in: texture_2d<f32>;
//#if bent
@group(0) @binding(20) var bent_in: texture_2d<f32>;
//#endif
//#endif

//#if bent
// A neighbour's bent normal `b` (r the visibility, gba the mean open
// direction) moved onto this pixel's normal `n0`: its component along the
// neighbour's normal `nq` goes along `n0` instead, its tangential part stays.
// The filter and the upsampling then average how the bent normal leans from
// its surface, not the neighbours' normals, so a pixel keeps its own
// normal's detail (at full resolution, in the upsampling). The visibility
// is averaged as it is.
fn onto_normal(b: vec4<f32>, nq: vec3<f32>, n0: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(b.r, b.gba + (n0 - nq) * dot(b.gba, nq));
}
//#endif
