//! Broken templates and out-of-range grids fail the build with a readable
//! message (the expected messages are the .stderr files next to each case).
//! The cases expand `ssgi::variants!` as an app does, through `ssgi`; their
//! crate depends on ssgi alone (one backend), so that trybuild checks them
//! against few dependencies and not the whole workspace's. That a valid grid
//! of another crate compiles and runs is `tests/variants.rs`'s
//! `a_reduced_grid_generates_only_its_variants`.

#[test]
fn generator_errors_fail_the_build() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/broken_template.rs");
    t.compile_fail("tests/ui/samples_out_of_range.rs");
    t.compile_fail("tests/ui/samples_too_many.rs");
    t.compile_fail("tests/ui/even_kernel.rs");
    t.compile_fail("tests/ui/mismatched_uniforms.rs");
}
