#!/usr/bin/env bash
# Installs the Debian 12 packages cellpotts needs that a fresh machine lacks.
# Runs apt-get only when something is missing; needs root (or sudo).
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libboost-dev libboost-math-dev catch2 libspdlog-dev libfmt-dev
  libxtensor-dev libtomlplusplus-dev libbenchmark-dev libpng-dev zlib1g-dev
  libplplot-dev plplot-driver-cairo libfftw3-dev libpugixml-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all packages present"
  exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
