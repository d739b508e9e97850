//! Broken templates and out-of-range grids fail the build with a readable
//! message (the expected messages are the .stderr files next to each case).

#[test]
fn generator_errors_fail_the_build() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/broken_template.rs");
    t.compile_fail("tests/ui/samples_out_of_range.rs");
    t.compile_fail("tests/ui/samples_too_many.rs");
    t.compile_fail("tests/ui/even_kernel.rs");
    t.compile_fail("tests/ui/mismatched_uniforms.rs");
    t.pass("tests/ui/reduced_grid.rs");
}
