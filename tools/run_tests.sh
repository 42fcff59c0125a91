#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install what is missing, build, run CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
tools/build.sh
cd "${BUILD_DIR:-build}"
ctest --output-on-failure -j "${JOBS:-$(nproc)}"
