#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build, generate the
# built-in `val` benchmark, and answer the toolkit's own question on it - does guidance replace
# post-hoc refinement? - through the experiment experiments/ablations/main_job.yaml: None / Sparse /
# Grid, each without and with the pdm refiner, on a stratified fifth of val (NR), printed as a
# table with 95 % intervals and paired deltas to None, and drawn as a figure
# (runs/experiments/main_job/main_job.png). Rerunning resumes; EXPERIMENT=<file> runs another one.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
bin=${BUILD_DIR:-build}/g2dp
experiment=${EXPERIMENT:-experiments/ablations/main_job.yaml}
[ -f data/suites/val/index.json ] || "$bin" scenarios generate --suite val
"$bin" experiment run "$experiment" --threads "${JOBS:-$(nproc)}"
name=$(basename "$experiment" .yaml)
"$bin" experiment merge "runs/experiments/$name" --out "runs/experiments/$name/$name.csv.gz"
"$bin" experiment report "$experiment" --rows "runs/experiments/$name/$name.csv.gz"
baseline=$(sed -n 's/^baseline: *//p' "$experiment")
tools/plot_deltas.py "runs/experiments/$name/$name.csv.gz" "runs/experiments/$name/$name.png" \
  ${baseline:+--baseline "$baseline"}
