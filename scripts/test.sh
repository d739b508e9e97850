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
# in the workspace's target directory (the profile in .cargo/config.toml is
# the workspace's, so the dependencies built for the tests are reused), and
# takes a registry crate of the same name and version to be unchanged: so
# ssgi's own crates of an earlier run (their builds, their unpacked sources)
# are removed first.
cargo clean --quiet -p ssgi-templates -p ssgi-macros -p ssgi -p ssgi-tools
rm -rf "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/ssgi-*0.1.0 "${CARGO_HOME:-$HOME/.cargo}"/registry/src/-*/ssgi-0.1.0
cargo package --workspace --quiet
# An app outside the workspace with its own grid, depending on ssgi only: it
# builds and runs on lavapipe (in the same target directory, for the
# dependencies it shares with the workspace).
(cd examples/embed && cargo fmt --check && CARGO_TARGET_DIR=../../target cargo run --quiet)
test -s examples/embed/out/embed.ppm
