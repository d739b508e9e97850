#!/usr/bin/env bash
# The README's estimator picture (docs/images/estimators.png): SSAO
# visibility of the four scenes at the converged configuration (50 samples,
# full resolution, no filter), 1024x768. Columns: the paper's estimator
# (point, bias 0.02), then the default (see the README's "Estimators").
# Needs ImageMagick's `convert`.
cd "$(dirname "$0")/.."
source scripts/setup.sh
command -v convert >/dev/null || { echo "needs ImageMagick: apt-get install imagemagick"; exit 1; }
cargo build --release --quiet
tmp=$(mktemp -d)
converged=(--method ssao --samples 50 --scale 1 --filter 1)
for s in dragon buddha cornell boxes; do
    ./target/release/ssgi render --scene "$s" "${converged[@]}" --estimator point --bias 0.02 --out "$tmp/$s-point" >/dev/null
    ./target/release/ssgi render --scene "$s" "${converged[@]}" --out "$tmp/$s-default" >/dev/null
    convert "$tmp/$s-point/occlusion.png" "$tmp/$s-default/occlusion.png" -resize 400x300 +append "$tmp/row-$s.png"
done
mkdir -p docs/images
convert "$tmp"/row-{dragon,buddha,cornell,boxes}.png -append docs/images/estimators.png
rm -rf "$tmp"
echo "wrote docs/images/estimators.png"
