#!/usr/bin/env bash
# The test command: formatting, lints, every test on lavapipe, the docs, the
# packages, and a downstream app built from the library alone. Each step's
# time is printed at the end (docs/testing.md).
cd "$(dirname "$0")/.."
source scripts/setup.sh
# lavapipe compiles each pipeline with LLVM at its first dispatch, and on a
# new machine (an empty shader cache) that compile was most of the tests'
# running time; the tests' frames are small. Without LLVM's optimisation
# passes it compiles ~3x faster; what the shaders compute is the same, and
# every tolerance is unchanged (docs/testing.md). The bench and the renders
# keep the optimised driver.
export GALLIVM_PERF=nopt

times=()
step() {
    local start=$SECONDS
    "$@"
    times+=("$(printf '%5d s  %s' $((SECONDS - start)) "$*")")
}

embed() {
    # An app outside the workspace with its own grid, depending on ssgi only:
    # it builds and runs on lavapipe (in the workspace's target directory,
    # for the dependencies it shares with it).
    (cd examples/embed && cargo fmt --check && CARGO_TARGET_DIR=../../target cargo run --quiet)
    test -s examples/embed/out/embed.ppm
}

step cargo fmt --all --check
# The lints: the tests' build compiles the workspace's own crates, every
# target, with clippy's driver, as `cargo clippy --workspace --all-targets
# -- -D warnings` would (the driver is rustc with clippy's lints, and
# CLIPPY_ARGS is how cargo-clippy hands it its arguments); so they are
# compiled once, linted and built, where `cargo clippy` would check them and
# every dependency a second time (docs/testing.md). The dependencies are
# compiled by rustc alone, as under `cargo clippy`.
clippy_driver=$(command -v clippy-driver) || {
    echo "clippy-driver not found: install clippy (rustup component add clippy)" >&2
    exit 1
}
export RUSTC_WORKSPACE_WRAPPER=$clippy_driver CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
step cargo test --workspace --all-targets --no-run --quiet
step cargo test --workspace --no-fail-fast
# Every public item documented, every intra-doc link resolved.
RUSTDOCFLAGS="-D warnings" step cargo doc --workspace --no-deps --quiet
# The packages and the app below are built as a user builds them.
unset RUSTC_WORKSPACE_WRAPPER CLIPPY_ARGS
# Each crate packages, and builds from its packaged sources alone: the
# library with the one backend that examples/embed takes (its default
# backends are built and tested above, and the sources are the same), so
# that the app below reuses the wgpu and naga that ssgi's verification built
# and compiles only ssgi's crates and its own (docs/testing.md). Cargo
# verifies each crate against the others' packages through a local registry,
# in the workspace's target directory (the profile in .cargo/config.toml is
# the workspace's, so what the packages share with it is reused), and takes
# a registry crate of the same name and version to be unchanged: so ssgi's
# own crates of an earlier run (their builds, their unpacked sources) are
# removed first.
step cargo clean --quiet -p ssgi-templates -p ssgi-macros -p ssgi -p ssgi-tools
rm -rf "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/ssgi-*0.1.0 "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/ssgi-0.1.0
step cargo package --workspace --exclude ssgi-compile-fail --no-default-features --features ssgi/vulkan --quiet
step embed

printf 'test.sh: %s\n' "${times[@]}"
echo "test.sh: ${SECONDS} s in all"
