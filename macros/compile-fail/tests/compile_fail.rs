//! Broken templates and out-of-range grids fail the build with a readable
//! message (the expected messages are the .stderr files next to each case).
//! The cases expand the generator itself, `ssgi_macros::variants!` (what
//! `ssgi::variants!` re-exports), and each fails inside it, so their crate
//! depends on the generator alone and trybuild builds nothing else. That a
//! valid grid of another crate compiles and runs, through `ssgi`, is
//! `tests/variants.rs`'s `a_reduced_grid_generates_only_its_variants`.

#[test]
fn generator_errors_fail_the_build() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/broken_template.rs");
    t.compile_fail("tests/ui/samples_out_of_range.rs");
    t.compile_fail("tests/ui/samples_too_many.rs");
    t.compile_fail("tests/ui/even_kernel.rs");
    t.compile_fail("tests/ui/mismatched_uniforms.rs");
}
