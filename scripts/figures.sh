#!/usr/bin/env bash
# Regenerates the README's pictures (docs/images/) and timing table
# (docs/timings.md): the four scenes with no GI, SSAO and SSDO at the paper's
# settings, 1024x768, every output; the timings of the lit composite alone
# (`--outputs final`, the fused resolve) beside them. Needs ImageMagick's
# `convert` for the montages.
cd "$(dirname "$0")/.."
source scripts/setup.sh
command -v convert >/dev/null || { echo "needs ImageMagick: apt-get install imagemagick"; exit 1; }
cargo build --release --quiet
tmp=$(mktemp -d)
for s in dragon buddha cornell boxes; do
    for m in none ssao ssdo; do
        ./target/release/ssgi render --scene "$s" --method "$m" --out "$tmp/$s-$m" --timings > "$tmp/$s-$m.txt"
    done
    convert "$tmp/$s-none/final.png" "$tmp/$s-ssao/final.png" "$tmp/$s-ssdo/final.png" -resize 400x300 +append "$tmp/row-$s.png"
    convert "$tmp/$s-ssao/occlusion.png" "$tmp/$s-ssdo/occlusion.png" "$tmp/$s-ssdo/bounce.png" -resize 400x300 +append "$tmp/buf-$s.png"
    # The paper's SSDOv: 20 to 50 samples per tile from the importance map.
    ./target/release/ssgi render --scene "$s" --samples adaptive --counts 20,30,40,50 --budget 30 --out "$tmp/$s-ssdov" --timings > "$tmp/$s-ssdov.txt"
    # What an app that wants only the lit composite runs.
    for m in ssao ssdo; do
        ./target/release/ssgi render --scene "$s" --method "$m" --outputs final --out "$tmp/$s-$m-final" --timings > "$tmp/$s-$m-final.txt"
    done
    ./target/release/ssgi render --scene "$s" --samples adaptive --counts 20,30,40,50 --budget 30 --outputs final --out "$tmp/$s-ssdov-final" --timings > "$tmp/$s-ssdov-final.txt"
    convert "$tmp/$s-ssdo/final.png" "$tmp/$s-ssdov/final.png" "$tmp/$s-ssdov/importance.png" "$tmp/$s-ssdov/tiles.png" -resize 300x225 +append "$tmp/adaptive-$s.png"
    # Bent normals beside the normals they bend (docs/bent-normals.md).
    ./target/release/ssgi render --scene "$s" --method ssao --outputs occlusion,bent_normals --out "$tmp/$s-bent" > /dev/null
    convert "$tmp/$s-bent/normals.png" "$tmp/$s-bent/bent_normals.png" -resize 400x300 +append "$tmp/bent-$s.png"
done
mkdir -p docs/images
# The moving scene's motion vectors (docs/temporal.md).
./target/release/ssgi render --scene cornell-moving --frames 3 --size 400x300 --out "$tmp/moving" > /dev/null
cp "$tmp/moving/motion.png" docs/images/motion.png
convert "$tmp"/row-{dragon,buddha,cornell,boxes}.png -append docs/images/figure2.png
convert "$tmp"/buf-{dragon,buddha,cornell,boxes}.png -append docs/images/buffers.png
convert "$tmp"/adaptive-{dragon,buddha,cornell,boxes}.png -append docs/images/adaptive.png
convert "$tmp"/bent-{dragon,buddha,cornell,boxes}.png -append docs/images/bent_normals.png
{
    echo "Device: $(grep -o '"device": "[^"]*"' "$tmp/dragon-ssdo/summary.json" | cut -d'"' -f4)"
    echo
    for s in dragon buddha cornell boxes; do
        for m in ssao ssdo ssdov; do
            echo "### $s, $m, --outputs final"
            echo '```'
            cat "$tmp/$s-$m-final.txt"
            echo '```'
            echo "### $s, $m, every output"
            echo '```'
            cat "$tmp/$s-$m.txt"
            echo '```'
        done
    done
} > docs/timings.md
rm -rf "$tmp"
echo "wrote docs/images/figure2.png, buffers.png, adaptive.png, bent_normals.png, motion.png and docs/timings.md"
