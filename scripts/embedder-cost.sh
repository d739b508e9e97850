#!/usr/bin/env bash
# What ssgi costs an app that embeds it: the normal-dependency crate count,
# any C/C++ build in the tree, and the clean release build time of
# examples/embed (its own one-configuration grid, Vulkan only), built against
# HEAD, against HEAD with ssgi's default features (wgpu's default backends),
# and against BASELINE (a commit, default: the last one before the crate
# split, which had no backend features), one after the other on this machine. Both from clean checkouts of the
# commits (not the working tree); nothing else should be compiling meanwhile.
#
#   ./scripts/embedder-cost.sh [BASELINE]
cd "$(dirname "$0")/.."
source scripts/setup.sh
baseline=${1:-49c80de}
work=$(mktemp -d)
git worktree add --quiet --detach "$work/baseline" "$baseline"
git worktree add --quiet --detach "$work/current" HEAD
trap 'git worktree remove --force "$work/baseline"; git worktree remove --force "$work/current"; rm -rf "$work"' EXIT

for side in baseline current-defaults current; do
    root="$work/${side%-defaults}"
    app="$work/app-$side"
    mkdir -p "$app"
    cp -r "$work/current/examples/embed/src" "$work/current/examples/embed/Cargo.toml" "$app/"
    sed -i "s|path = \"../..\"|path = \"$root\"|" "$app/Cargo.toml"
    if [[ $side != current ]]; then
        sed -i 's|, default-features = false, features = \["vulkan"\]||' "$app/Cargo.toml"
    fi
    if [[ $side == baseline ]]; then
        # The same app in the baseline's API: it sized the pipeline by hand
        # and had no Registry::config.
        sed -i -e 's|Pipeline::new(&device, &queue, &VARIANTS, config, &inputs)|Pipeline::new(\&device, \&queue, \&VARIANTS, config, W, H)|' \
            -e 's|\.\.VARIANTS\.config() }|method: ssgi::Method::Ssdo, filter_kernel: 5, ..Default::default() }|' "$app/src/main.rs"
    fi
    (cd "$app" && cargo generate-lockfile --quiet)
    crates=$(cd "$app" && cargo tree -e normal --prefix none -p ssgi | sed 's/ (.*//' | sort -u | wc -l)
    native=$(cd "$app" && cargo tree -e normal,build --prefix none -p ssgi | grep -cE '^(cc|cmake) ' || true)
    start=$(date +%s.%N)
    (cd "$app" && CARGO_TARGET_DIR="$app/target" cargo build --release --quiet)
    end=$(date +%s.%N)
    printf '%-16s ssgi normal dependencies: %3d crates; cc/cmake builds: %d; clean release build of the app: %.0f s\n' \
        "$side" "$crates" "$native" "$(echo "$end - $start" | bc)"
done
wgpu=$(cargo tree -e normal --prefix none -p wgpu | sed 's/ (.*//' | sort -u | wc -l)
echo "wgpu alone: $wgpu crates"
