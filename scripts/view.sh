#!/usr/bin/env bash
# Opens the viewer on a bundled scene (default: the dragon); arguments go to
# `ssgi view` (see `--help`). Needs a display: on a machine without one, run
# it under a virtual X server, `xvfb-run -a ./scripts/view.sh --script FILE`.
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo run --release --quiet --bin ssgi -- view "$@"
