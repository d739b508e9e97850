#!/usr/bin/env bash
# The estimator sweep committed in bench/lavapipe-estimators: the four scenes
# at 512x384, 2048-ray truth, its noise checked on cornell against 8192 rays.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo run --release -p ssgi-tools --bin ssgi -- bench --estimators --truth-check cornell --out bench/lavapipe-estimators "$@"
