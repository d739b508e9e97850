#!/usr/bin/env bash
# Renders a bundled scene: by default the dragon with SSDO at the paper's
# settings (10 samples, 7x7 filter, 3x3 upsampling, half resolution) into out/.
# Arguments go to `ssgi render` (see `--help`).
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo run --release --quiet --bin ssgi -- render "$@"
