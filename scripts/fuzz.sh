#!/usr/bin/env bash
# The long fuzz run: repeats tests/fuzz.rs (release build, fresh random seeds
# each round) for at least MINUTES minutes (default 10) and prints the totals.
cd "$(dirname "$0")/.."
source scripts/setup.sh
minutes=${1:-10}
cases=${CASES:-20000}
cargo test --release --test integration --no-run --quiet
start=$(date +%s); rounds=0
while (( $(date +%s) - start < minutes * 60 )); do
    PROPTEST_CASES=$cases cargo test --release --quiet --test integration fuzz:: >/dev/null 2>&1 || { echo "FAILED in round $((rounds + 1)):"; PROPTEST_CASES=$cases cargo test --release --test integration fuzz::; exit 1; }
    rounds=$((rounds + 1))
done
echo "fuzz: $rounds rounds x 4 properties x $cases cases = $((rounds * 4 * cases)) cases in $(( $(date +%s) - start )) s, no failure"
