#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build, generate the
# built-in `val` benchmark suite, and run the closed-loop comparison of every planner that is
# available on it (non-reactive and reactive), printing the table in the paper's format.
# Results land in runs/main/ (CSV per planner + provenance JSON + table.md).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
bin=${BUILD_DIR:-build}/g2dp
suite=${SUITE:-val}
out=${OUT_DIR:-runs/main}
mkdir -p "$out"
"$bin" scenarios generate --suite "$suite"
"$bin" scenarios render data/suites/"$suite" --out "$out/render" --limit 14
planners=${PLANNERS:-$("$bin" simulate --list-planners)}
for p in $planners; do
  "$bin" simulate --suite "$suite" --planner "$p" --mode nr,r --out "$out/$p"
done
"$bin" simulate --table "$out" | tee "$out/table.md"
