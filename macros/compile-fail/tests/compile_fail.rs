//! Broken templates and out-of-range grids fail the build with a readable
//! message (the expected messages are the .stderr files next to each case).
//! The cases expand the generator itself, `ssgi_macros::variants!` (what
//! `ssgi::variants!` re-exports), and each fails inside it, so their crate
//! depends on the generator alone and trybuild builds nothing else. That a
//! valid grid of another crate compiles and runs, through `ssgi`, is
//! `tests/variants.rs`'s `a_reduced_grid_generates_only_its_variants`.

#[test]
fn generator_errors_fail_the_build() {
    build_the_cases_unoptimised();
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/broken_template.rs");
    t.compile_fail("tests/ui/unknown_flag.rs");
    t.compile_fail("tests/ui/samples_out_of_range.rs");
    t.compile_fail("tests/ui/samples_too_many.rs");
    t.compile_fail("tests/ui/even_kernel.rs");
    t.compile_fail("tests/ui/mismatched_uniforms.rs");
}

/// trybuild builds the cases as a project of its own, under
/// `<target>/tests/trybuild/`, with RUSTFLAGS of its own, so it reuses
/// nothing of the workspace's build and compiles the generator and naga
/// again. Cargo reads the nearest `.cargo/config.toml` over the workspace's,
/// and this one builds them unoptimised there: each case expands a variant
/// or two, where the workspace's opt-level 2 is for the default grid's 1,688
/// (the cases' build took 40 s with it and 23 s without, docs/testing.md).
/// Where the test binary is not in `<target>/debug/deps` (a `--target`
/// build), nothing is written and the cases build as before.
fn build_the_cases_unoptimised() {
    let Some(target) = std::env::current_exe().ok().and_then(|exe| exe.ancestors().nth(3).map(|d| d.to_path_buf()))
    else {
        return;
    };
    if !target.join("debug").is_dir() {
        return;
    }
    let dir = target.join("tests").join("trybuild").join(".cargo");
    let config = "# Written by macros/compile-fail/tests/compile_fail.rs.\n\
                  [profile.dev.package.naga]\nopt-level = 0\n[profile.dev.package.ssgi-macros]\nopt-level = 0\n";
    std::fs::create_dir_all(&dir)
        .and_then(|()| std::fs::write(dir.join("config.toml"), config))
        .unwrap_or_else(|e| panic!("writing {}: {e}", dir.display()));
}
