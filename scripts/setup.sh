#!/usr/bin/env bash
# Installs every Debian 12 package teachbench needs to build, run and test.
# Idempotent: safe to run again. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libode-dev libfcl-dev libassimp-dev liburdfdom-dev libtinyxml2-dev
  nlohmann-json3-dev libcli11-dev libhdf5-dev libstb-dev zlib1g-dev
  libimgui-dev libglfw3-dev libegl-dev libgl-dev libopengl-dev libgles-dev
  libegl-mesa0 libgl1-mesa-dri libglx-mesa0 mesa-utils
  libgtest-dev libgmock-dev libbenchmark-dev
  libdart-external-odelcpsolver-dev libmujoco-dev
  libtorch-dev libopenblas0-openmp python3-torch
  python3 python3-h5py python3-numpy python3-pandas
  pybind11-dev python3-dev python3-pytest python3-matplotlib
  xvfb xauth ffmpeg fonts-dejavu-core
  clang libclang-rt-14-dev slurm-wlm munge
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  # `import teachbench` without PYTHONPATH (the package the build makes in build/python)
  bash "$(dirname "$0")/python_path.sh"
  exit 0
fi

echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
bash "$(dirname "$0")/python_path.sh"
