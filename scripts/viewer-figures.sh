#!/usr/bin/env bash
# The viewer's README picture (docs/images/viewer.png) and its frame-time
# measurement (bench/lavapipe-viewer), both in a real window under Xvfb.
cd "$(dirname "$0")/.."
source scripts/setup.sh
cargo build --release --quiet --bin ssgi
view() { xvfb-run -a -s "-screen 0 1280x1024x24" ./target/release/ssgi view --scene dragon --size 1024x768 "$@"; }
view --script docs/viewer-screenshot.txt --out target/viewer-screenshot
cp target/viewer-screenshot/viewer/screen.png docs/images/viewer.png
view --script bench/lavapipe-viewer/script.txt --out bench/lavapipe-viewer | tee bench/lavapipe-viewer/results.txt
