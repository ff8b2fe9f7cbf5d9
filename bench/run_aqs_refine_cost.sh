#!/usr/bin/env bash
# Cost per unit strain of refined AQS events: a 3D N = 1024 run from a random
# start (phi 0.66, strain 0.1 in steps of 1e-4, events bisected to 1e-6),
# minimisations, force evaluations and events per unit strain, and wall time.
# Give several binaries (e.g. before and after a change) to compare them;
# MAX_STEPS lists aqs.max_strain_step values to run each binary with (0 =
# the fixed refined step, e.g. "0 1.6e-3" compares it with the adaptive step).
# The minimisations and force evaluations count the tries a bisection
# reverted when the run file has them (the aqs table's minimisations and
# all_force_evaluations columns), else the accepted steps only.
#
# usage: bench/run_aqs_refine_cost.sh [GRANFLOW_BINARY ...] > table.md
# env:   PARTICLES (default 1024), STRAIN (default 0.1), THREADS (default 2),
#        MAX_STEPS (default 0)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -eq 0 ] && set -- "$root/build/granflow"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
n=${PARTICLES:-1024}
strain=${STRAIN:-0.1}
echo "| binary | aqs.max_strain_step | minimisations / strain | force evaluations / strain | events / strain | wall time (s) |"
echo "|---|---|---|---|---|---|"
for gf in "$@"; do
  for max in ${MAX_STEPS:-0}; do
    extra=()
    [ "$max" != 0 ] && extra=(--set aqs.max_strain_step="$max")
    /usr/bin/time -f "%e" -o "$work/time" "$gf" aqs --quiet --overwrite -o "$work/run.h5" --threads "${THREADS:-2}" \
      --set system.particles="$n" --set aqs.strain="$strain" --set aqs.refine=true --set aqs.min_strain_step=1e-6 \
      --set aqs.snapshot_every=0 "${extra[@]}" > /dev/null
    /usr/bin/python3 - "$work/run.h5" "$strain" "$gf" "$(cat "$work/time")" "$max" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r")
g = float(sys.argv[2])
t = f["/granflow/aqs"]
rows = int(t["minimisations"][()].sum()) if "minimisations" in t else t["step"].shape[0]
evals = int(t["all_force_evaluations" if "all_force_evaluations" in t else "force_evaluations"][()].sum())
events = f["/granflow/events/step"].shape[0]
print(f"| {sys.argv[3]} | {sys.argv[5]} | {rows / g:.4g} | {evals / g:.4g} | {events / g:.4g} | {sys.argv[4]} |")
PY
  done
done
