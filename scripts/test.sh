#!/usr/bin/env bash
# Sets everything up, checks the layering, builds, and runs every test through
# CTest (headless: EGL).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/check_layering.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"${TB_JOBS:-$(nproc)}" "$@"
