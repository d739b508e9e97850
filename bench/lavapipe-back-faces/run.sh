#!/usr/bin/env bash
# The back-face bench committed in bench/lavapipe-back-faces: the four scenes
# and the held-out CornellBox-Original.obj at 512x384, 2048-ray truth (cached
# in bench/cache/ after the first run, about 6 minutes to trace here), then
# 2 minutes.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo run --release -p ssgi-tools --bin ssgi -- bench --back-faces --out bench/lavapipe-back-faces "$@"
