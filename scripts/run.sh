#!/usr/bin/env bash
# Sets everything up, builds the teachbench executable (only that target: the
# tests and benchmarks are built by scripts/test.sh) and runs the main job on
# the bundled default scene (bed_bathing): the GUI when a display is available,
# otherwise the headless mode, which renders the scene to a PNG and prints its path.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
TB_BUILD_TARGET=teachbench bash scripts/build.sh
exec ./build/app/teachbench "$@"
