#!/usr/bin/env bash
# Configures and builds teachbench into ./build (Release; set TB_BUILD_TYPE to change).
# Extra CMake arguments: TB_CMAKE_ARGS (e.g. "-DTB_WERROR=ON", as .ci/run sets), then "$@".
# TB_BUILD_TARGET builds one target instead of everything (scripts/run.sh: teachbench).
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${TB_JOBS:-$(nproc)}"
read -r -a EXTRA <<<"${TB_CMAKE_ARGS:-}"
cmake -S . -B build -DCMAKE_BUILD_TYPE="${TB_BUILD_TYPE:-Release}" "${EXTRA[@]}" "$@" >/dev/null
if [ -n "${TB_BUILD_TARGET:-}" ]; then
  cmake --build build -j"$JOBS" --target "$TB_BUILD_TARGET"
else
  cmake --build build -j"$JOBS"
fi
