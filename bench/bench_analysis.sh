#!/usr/bin/env bash
# Builds and runs the analysis benchmark (one N = 65536 3D snapshot, then the
# whole analysis of 20 frames) on 2 threads. Arguments pick parts:
# spectrum direct pair vorticity clusters run (default all). BENCH_REPS=n:
# the median of n runs of each single-snapshot part.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRANFLOW_BENCH=ON >/dev/null
cmake --build build -j2 --target bench_analysis >/dev/null
OMP_WAIT_POLICY=passive OMP_NUM_THREADS=${THREADS:-2} build/bench/bench_analysis "$@"
