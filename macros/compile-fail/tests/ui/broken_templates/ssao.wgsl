// Replaces shader_templates/ssao.wgsl for tests/ui/broken_template.rs: a
// template whose one expression is cut short, so the build must fail with
// naga's parse error at this file and line.
//#include common.wgsl

const SAMPLE_COUNT: u32 = 10u; //#param
const TILE_SIZE: u32 = 8u; //#param
const MARCH_STEPS: u32 = 2u; //#param

@compute @workgroup_size(TILE_SIZE, TILE_SIZE, 1)
fn main() {
    let radius = 1.0 +;
}
