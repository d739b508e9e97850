// The specialisation and the inputs both occlusion passes (ssao.wgsl,
// ssdo.wgsl) share; each declares its outputs from binding 5 on.
//#if generic
//#include generic.wgsl
var<private> SAMPLE_COUNT: u32;
//#else
const SAMPLE_COUNT: u32 = 10u; //#param
//#endif
const TILE_SIZE: u32 = 8u; //#param
const MARCH_STEPS: u32 = 2u; //#param
// One sample of the unrolled loop: tangent-space direction (xyz) and distance
// as a fraction of the radius (w). The generator redefines it per iteration.
const SAMPLE: vec4<f32> = vec4<f32>(0.0, 0.0, 1.0, 1.0);

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
//#if back
// Hardware depth in r and, from the back-face layer, the thickness of the
// surface shown in g (downsample.wgsl).
//#endif
@group(0) @binding(1) var depth_tex: texture_2d<f32>;
@group(0) @binding(2) var normal_tex: texture_2d<f32>;
@group(0) @binding(3) var point_sampler: sampler;
@group(0) @binding(4) var<storage, read> tile_list: TileList;
