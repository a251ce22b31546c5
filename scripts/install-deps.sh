#!/usr/bin/env bash
# Installs what propice needs to build, test and render, from Debian 12's archive (as root).
set -euo pipefail
packages=(
  build-essential cmake pkg-config clang-format clang-14 libclang-rt-14-dev
  libeigen3-dev libhwy-dev libxsimd-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev
  libvtk9-dev libpng-dev jq libosmesa6-dev libglfw3-dev libimgui-dev
  xvfb xauth xdotool imagemagick ffmpeg
  lammps lammps-examples openmpi-bin
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi
