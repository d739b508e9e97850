#!/usr/bin/env bash
# The test command: formatting, lints, every test on lavapipe, the docs, the
# packages, and a downstream app built from the library alone.
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace --no-fail-fast
# Every public item documented, every intra-doc link resolved.
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
# Each crate packages, and builds from its packaged sources alone. Cargo
# verifies each crate against the others' packages through a local registry,
# and takes a registry crate of the same name and version to be unchanged
# (its unpacked sources, its build): so nothing of an earlier run is kept.
rm -rf target/packaged "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/ssgi-*0.1.0 "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/ssgi-0.1.0
cargo package --workspace --quiet --target-dir target/packaged
# An app outside the workspace with its own grid, depending on ssgi only: it
# builds and runs on lavapipe.
(cd examples/embed && cargo fmt --check && cargo run --quiet)
test -s examples/embed/out/embed.ppm
