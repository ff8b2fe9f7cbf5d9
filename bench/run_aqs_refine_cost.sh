#!/usr/bin/env bash
# Cost per unit strain of refined AQS events: a 3D N = 1024 run from a random
# start (phi 0.66, strain 0.1 in steps of 1e-4, events bisected to 1e-6),
# minimisations, force evaluations and events per unit strain, and wall time.
# Give several binaries (e.g. before and after a change) to compare them.
#
# usage: bench/run_aqs_refine_cost.sh [GRANFLOW_BINARY ...] > table.md
# env:   PARTICLES (default 1024), STRAIN (default 0.1), THREADS (default 2)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -eq 0 ] && set -- "$root/build/granflow"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
n=${PARTICLES:-1024}
strain=${STRAIN:-0.1}
echo "| binary | minimisations / strain | force evaluations / strain | events / strain | wall time (s) |"
echo "|---|---|---|---|---|"
for gf in "$@"; do
  /usr/bin/time -f "%e" -o "$work/time" "$gf" aqs --quiet --overwrite -o "$work/run.h5" --threads "${THREADS:-2}" \
    --set system.particles="$n" --set aqs.strain="$strain" --set aqs.refine=true --set aqs.min_strain_step=1e-6 \
    --set aqs.snapshot_every=0 > /dev/null
  /usr/bin/python3 - "$work/run.h5" "$strain" "$gf" "$(cat "$work/time")" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
g = float(sys.argv[2])
rows = f["/granflow/aqs/step"].shape[0]
evals = int(f["/granflow/aqs/force_evaluations"][()].sum())
events = f["/granflow/events/step"].shape[0]
print(f"| {sys.argv[3]} | {rows / g:.4g} | {evals / g:.4g} | {events / g:.4g} | {sys.argv[4]} |")
PY
done
