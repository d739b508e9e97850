#!/usr/bin/env bash
# The back-face bench at issue 24's size, committed in
# bench/lavapipe-back-faces-1024: the same settings as
# bench/lavapipe-back-faces at 1024x768, with a 1024-ray truth (its noise is
# in results.md; cached in bench/cache/ after the first run); 11 minutes
# here, the truths traced.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo run --release -p ssgi-tools --bin ssgi -- bench --back-faces --size 1024x768 --gt-samples 1024 --out bench/lavapipe-back-faces-1024 "$@"
