#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build, generate the
# built-in `val` benchmark suite, render it, and run the closed-loop comparison (non-reactive and
# reactive) of the baselines and the shipped diffusion planner (checkpoints/denoiser_g2dp), then
# the comparison table. Results land in runs/main/<planner>/ (CSV rows + provenance JSON).
# PLANNERS="..." picks other planners (e.g. grid, sparse_oracle; see experiments/configs/guidance).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
bin=${BUILD_DIR:-build}/g2dp
suite=${SUITE:-val}
out=${OUT_DIR:-runs/main}
mkdir -p "$out"
[ -f "data/suites/$suite/index.json" ] || "$bin" scenarios generate --suite "$suite"
"$bin" scenarios render "data/suites/$suite" --out "$out/render"
planners=${PLANNERS:-log_replay idm constant_velocity unguided}
for p in $planners; do
  "$bin" simulate --suite "data/suites/$suite" --planner "$p" --mode nr,r --out "$out/$p"
done
dirs=(); for p in $planners; do dirs+=("$out/$p"); done
for mode in nr r; do "$bin" eval compare "${dirs[@]}" --mode "$mode"; done
