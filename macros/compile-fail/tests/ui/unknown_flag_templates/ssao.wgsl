// Replaces shader_templates/ssao.wgsl for tests/ui/unknown_flag.rs: a
// template that tests a flag no pass's declaration sets (a typo of `ssao`),
// so the build must fail naming this file, the line and the flag.
//#include common.wgsl

const SAMPLE_COUNT: u32 = 10u; //#param
const TILE_SIZE: u32 = 8u; //#param
const MARCH_STEPS: u32 = 2u; //#param

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main() {
    //#if ssoa
    let radius = 1.0;
    //#endif
}
