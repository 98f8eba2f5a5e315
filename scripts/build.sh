#!/usr/bin/env bash
# Configures and builds teachbench into ./build (Release; set TB_BUILD_TYPE to change).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${TB_JOBS:-$(nproc)}"
cmake -S . -B build -DCMAKE_BUILD_TYPE="${TB_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build build -j"$JOBS"
