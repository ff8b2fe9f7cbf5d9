#!/usr/bin/env bash
# Installs the Debian 12 packages granflow needs to build, test and plot.
# Idempotent: installs only what is missing, never recommends.
set -euo pipefail
packages=(g++ cmake make pkg-config
  libhdf5-dev libaec-dev zlib1g-dev hdf5-tools libcli11-dev libtomlplusplus-dev libfmt-dev nlohmann-json3-dev
  libnlopt-dev libnlopt-cxx-dev libsundials-dev libeigen3-dev libfftw3-dev
  libgtest-dev libbenchmark-dev
  python3 python3-numpy python3-h5py python3-matplotlib python3-pyflakes clang-format
  python3-dev python3-pybind11 python3-pytest
  snakemake)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq || echo "setup: apt-get update failed; trying the cached package lists"
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
