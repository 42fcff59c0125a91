#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build, generate the
# built-in `val` benchmark suite, render it, and run the closed-loop comparison (non-reactive and
# reactive) of the planners that need no trained weights, each printing its table in the paper's
# format. Results land in runs/main/<planner>/ (CSV rows + provenance JSON).
# PLANNERS="..." picks other planners (e.g. diffusion, grid once checkpoints/ holds their weights).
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
for p in ${PLANNERS:-log_replay idm constant_velocity}; do
  "$bin" simulate --suite "data/suites/$suite" --planner "$p" --mode nr,r --out "$out/$p"
done
