#!/usr/bin/env bash
# Installs every Debian 12 package the project needs (idempotent) and configures and builds it.
# Usage: scripts/setup.sh [build-dir]   (default: build). Needs root (or sudo) only to install.
#        scripts/setup.sh --deps-only  installs the packages and stops (scripts/sanitize.sh, fuzz.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build_dir="${1:-build}"

packages=(
  build-essential cmake pkg-config git
  libmujoco-dev libmujoco-samples libqhull-dev
  libtorch-dev libopenblas0-pthread libdnnl-dev
  libeigen3-dev libtinyxml2-dev nlohmann-json3-dev libcli11-dev
  libegl-dev libegl-mesa0 libgl1-mesa-dri libgl-dev libpng-dev
  libssl-dev libgtest-dev libbenchmark-dev
  ffmpeg gnuplot-nox
  pybind11-dev python3-dev python3-numpy python3-pytest python3-pandas python3-matplotlib
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [[ $build_dir == --deps-only ]]; then exit 0; fi

jobs=$(nproc)
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j"$jobs"
