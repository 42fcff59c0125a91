#!/usr/bin/env bash
# Configures and builds g2dp into build/ (Release). Extra arguments go to cmake's configure step,
# e.g. tools/build.sh -DG2DP_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug (then use BUILD_DIR=build-asan).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc)}
cmake -S . -B "$build_dir" -G Ninja "$@" >/dev/null
cmake --build "$build_dir" -j "$jobs"
