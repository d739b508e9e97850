#!/usr/bin/env bash
# The test command: formatting, lints, then every test on lavapipe.
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test --workspace --no-fail-fast
