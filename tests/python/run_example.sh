#!/usr/bin/env bash
# ctest's python_example: examples/python/spectrum_from_arrays.py on a tiny
# MD run, in a temporary folder; the figure must be written.
# Usage: run_example.sh GRANFLOW_BINARY EXAMPLE_SCRIPT
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$1" md --set system.particles=256 --set packing.relax_kinetic_energy=1e-4 --set shear.rate=1e-2 \
  --set md.steps=1500 --set output.snapshot_every=0.2 --threads 2 --quiet -o "$work/run.h5"
# L ~ 7: the default fit range holds too few shells, so widen it (as tests/cli/test_analyze.sh).
/usr/bin/python3 "$2" "$work/run.h5" -o "$work/figures" --fit-k-max 5.3
test -s "$work/figures/spectrum.png"
