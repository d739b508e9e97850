#!/usr/bin/env bash
# The back-face bench committed in bench/lavapipe-back-faces: the back-face
# layer, march's step count and Bevy's bitmask settings, on the four scenes and the held-out
# CornellBox-Original.obj at 512x384, 2048-ray truth (cached in bench/cache/
# after the first run); 10 minutes here, the truths traced.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo run --release -p ssgi-tools --bin ssgi -- bench --back-faces --out bench/lavapipe-back-faces "$@"
