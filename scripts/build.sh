#!/usr/bin/env bash
# Configures and builds teachbench into ./build (Release with debug info).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${TB_JOBS:-$(nproc)}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
cmake --build build -j"$JOBS"
