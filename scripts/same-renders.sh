#!/usr/bin/env bash
# Renders eleven configurations (SSDO, SSAO at full resolution, adaptive, the
# lighting alone, the generic shader, three temporal orbits, bent normals of
# SSAO and of SSDO at half and full resolution)
# with the `ssgi` of BASELINE and of HEAD, and compares their EXR and PNG
# outputs byte for byte: a refactor that should change nothing must print no
# DIFFERS.
#
#   ./scripts/same-renders.sh BASELINE
cd "$(dirname "$0")/.."
source scripts/setup.sh
baseline=${1:?usage: same-renders.sh BASELINE}
work=$(mktemp -d)
git worktree add --quiet --detach "$work/baseline" "$baseline"
git worktree add --quiet --detach "$work/current" HEAD
trap 'git worktree remove --force "$work/baseline"; git worktree remove --force "$work/current"; rm -rf "$work"' EXIT
for side in baseline current; do
    (cd "$work/$side" && cargo build --release --quiet --bin ssgi --target-dir "$work/target-$side")
done
run() {
    local name=$1
    shift
    for side in baseline current; do
        # Its progress (stderr) is shown only if the render fails.
        (cd "$work/$side" && "$work/target-$side/release/ssgi" render "$@" --out "$work/out-$side-$name" \
            >/dev/null 2>"$work/log-$side-$name") || { cat "$work/log-$side-$name" >&2; exit 1; }
    done
    for f in occlusion.exr final.png occlusion.png bounce.png bent_normals.exr; do
        [[ -f $work/out-baseline-$name/$f ]] || continue
        if cmp -s "$work/out-baseline-$name/$f" "$work/out-current-$name/$f"; then
            echo "$name $f identical"
        else
            echo "$name $f DIFFERS"
        fi
    done
}
run dragon-ssdo --scene dragon --size 512x384
run cornell-ssao --scene cornell --method ssao --samples 20 --scale 1 --size 320x240
run boxes-adaptive --scene boxes --samples adaptive --counts 20,30,40,50 --budget 30 --size 320x240
run buddha-final --scene buddha --outputs final --size 320x240
run cornell-generic --scene cornell --shader generic --size 256x192
# Temporal accumulation along orbits (the last frame's files), with and
# without the temporal gradient, and the moving block's motion vectors.
run cornell-orbit --scene cornell --size 333x251 --frames 6 --camera-path orbit --orbit-degrees 1
run dragon-orbit-ssao --scene dragon --method ssao --size 400x300 --frames 6 --camera-path orbit --orbit-degrees 3 --gradient 0
run moving-block --scene cornell-moving --size 320x240 --frames 6
run dragon-bent --scene dragon --method ssao --outputs final,occlusion,bent_normals --size 301x203
# SSDO's bent normal: its third texture at half resolution, and at full.
run dragon-bent-ssdo --scene dragon --method ssdo --outputs final,occlusion,bounce,bent_normals --size 301x203
run cornell-bent-ssdo-full --scene cornell --method ssdo --scale 1 --outputs occlusion,bent_normals --size 160x120
