#!/usr/bin/env bash
# Times today's standalone resolve (or the passes named in PASSES, summed)
# against BASELINE's, interleaved across two builds: `ssgi render --outputs
# final --timings` of each, ROUNDS rounds (the order flips each round), for
# SSAO 20 and SSDO 10 at the paper's settings on the dragon at 1024x768.
# Prints, per configuration, the median of the per-round ratios (current /
# baseline) of those passes and of the whole GI, with their interquartile
# range. A target that is a ratio against "today's code" is measured this way.
#
#   [PASSES=filter_x,filter_y] ./scripts/against-baseline.sh BASELINE [ROUNDS] [EXTRA RENDER ARGS...]
cd "$(dirname "$0")/.."
source scripts/setup.sh
baseline=${1:?usage: against-baseline.sh BASELINE [ROUNDS] [RENDER ARGS...]}
rounds=${2:-8}
shift 2 2>/dev/null || shift 1
work=$(mktemp -d)
git worktree add --quiet --detach "$work/baseline" "$baseline"
trap 'git worktree remove --force "$work/baseline"; rm -rf "$work"' EXIT
(cd "$work/baseline" && cargo build --release --quiet --bin ssgi --target-dir "$work/target-baseline")
cargo build --release --quiet --bin ssgi
declare -A bin=([baseline]="$work/target-baseline/release/ssgi" [current]="target/release/ssgi")
for config in "--method ssao --samples 20" "--method ssdo --samples 10"; do
    for ((r = 0; r < rounds; r++)); do
        order=(baseline current)
        ((r % 2)) && order=(current baseline)
        for side in "${order[@]}"; do
            # shellcheck disable=SC2086
            "${bin[$side]}" render --outputs final --timings $config "$@" --out "$work/$side-$r" >/dev/null
        done
    done
    python3 - "$work" "$rounds" "$config" "${PASSES:-resolve}" <<'PY'
import json, sys
work, rounds, config, timed = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4].split(",")
def times(side, r):
    t = json.load(open(f"{work}/{side}-{r}/summary.json"))["timings"]
    passes = dict(zip(t["passes"], t["median_ms"]))
    gi = sum(ms for name, ms in passes.items() if name != "gbuffer")
    return sum(passes[p] for p in timed), gi
def spread(values):
    v = sorted(values)
    q = lambda p: v[round(p * (len(v) - 1))]
    return f"{q(0.5):.2f} ({q(0.25):.2f}–{q(0.75):.2f})"
rows = [(times("baseline", r), times("current", r)) for r in range(rounds)]
name = "+".join(timed)
print(f"{config}: {name} current/baseline {spread([c[0] / b[0] for b, c in rows])}, "
      f"GI {spread([c[1] / b[1] for b, c in rows])}; "
      f"baseline {name} {sorted(b[0] for b, _ in rows)[rounds // 2]:.1f} ms, GI {sorted(b[1] for b, _ in rows)[rounds // 2]:.1f} ms; "
      f"current {name} {sorted(c[0] for _, c in rows)[rounds // 2]:.1f} ms, GI {sorted(c[1] for _, c in rows)[rounds // 2]:.1f} ms ({rounds} rounds)")
PY
done
