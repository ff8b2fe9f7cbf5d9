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
exec "$(dirname "$0")/install_missing.sh" setup "${packages[@]}"
