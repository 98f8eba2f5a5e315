#!/usr/bin/env bash
# Sets everything up, builds, and runs the main job on the bundled default scene
# (bed_bathing): the GUI when a display is available, otherwise the headless
# mode, which renders the scene to a PNG and prints its path.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
exec ./build/app/teachbench "$@"
