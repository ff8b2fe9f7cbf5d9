#!/usr/bin/env bash
# The AQS half of the MD-vs-AQS cross-check (issue 27): 3D, phi = PHI, the
# studies' AQS settings (studies/seed_3d.yaml: strain_step 1e-4, events
# bisected to 1e-6, a frame every 200 steps), each size and seed run with
# the fixed refined step and with the adaptive step (aqs.max_strain_step =
# MAX_STEP), on THREADS threads. Per size and step scheme it prints the
# wall time (all seeds), minimisations per unit strain (the tries a
# bisection or a failed adaptive move reverted included), force evaluations
# per minimisation, seconds per force evaluation (wall time over all
# evaluations: the whole run's cost per evaluation), events per unit strain
# and seconds per event, then the total wall time of each scheme.
#
# The full bench is STRAIN=2 from each seed's random start (the issue's
# strain 0.1 to 2). PRESHEAR > 0 first shears each start to that strain at
# the unrefined step 1e-3 (not timed: only its state is used) and times
# STRAIN from there, in steady state; the summary then extrapolates the
# wall time to strain 2 per run. LAMMPS is not run here: its per-step cost
# is bench/run_aqs_vs_lammps.sh's.
#
# usage: bench/run_aqs_crosscheck.sh [GRANFLOW_BINARY] > table.md
# env:   SIZES (default "1024 2048 4096 8192"), SEEDS (default "1 2"),
#        STRAIN (default 2), PRESHEAR (default 0), PHI (default 0.66),
#        MAX_STEP (default 4e-4), SCHEMES (default "fixed adaptive"),
#        THREADS (default 2), KEEP (a directory to keep the run files in)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
strain=${STRAIN:-2}
pre=${PRESHEAR:-0}
work=${KEEP:-$(mktemp -d)}
mkdir -p "$work"
[ -n "${KEEP:-}" ] || trap 'rm -rf "$work"' EXIT
study=(--set system.dimension=3 --set system.volume_fraction="${PHI:-0.66}" --set aqs.strain_step=1e-4
  --set aqs.refine=true --set aqs.min_strain_step=1e-6 --set aqs.snapshot_every=200)
start=$(date +%s)
echo "| N | scheme | runs | wall time (s) | minimisations / strain | evaluations / minimisation | s / evaluation | events / strain | s / event | s / strain per run |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for n in ${SIZES:-1024 2048 4096 8192}; do
  for scheme in ${SCHEMES:-fixed adaptive}; do
    extra=()
    [ "$scheme" = adaptive ] && extra=(--set aqs.max_strain_step="${MAX_STEP:-4e-4}")
    jsons=()
    for seed in ${SEEDS:-1 2}; do
      init=()
      if [ "$pre" != 0 ]; then
        state="$work/pre_N${n}_s$seed.h5"
        [ -f "$state" ] || "$gf" aqs --quiet --overwrite -o "$state" --threads "${THREADS:-2}" "${study[@]}" \
          --set system.particles="$n" --set system.seed="$seed" --set aqs.strain="$pre" --set aqs.strain_step=1e-3 \
          --set aqs.refine=false --set aqs.snapshot_every=0 > /dev/null
        init=(--set "system.initial=\"$state\"")
      else
        init=(--set system.particles="$n" --set system.seed="$seed")
      fi
      out="$work/${scheme}_N${n}_s$seed"
      "$gf" aqs --quiet --overwrite -o "$out.h5" --summary-json "$out.json" --threads "${THREADS:-2}" "${study[@]}" \
        "${init[@]}" --set aqs.strain="$strain" "${extra[@]}" > /dev/null
      jsons+=("$out.json")
    done
    /usr/bin/python3 - "$n" "$scheme" "$strain" "${jsons[@]}" <<'PY'
import json, sys
n, scheme, strain = sys.argv[1], sys.argv[2], float(sys.argv[3])
runs = [json.load(open(p)) for p in sys.argv[4:]]
wall = sum(r["wall_seconds"] for r in runs)
mins = sum(r["minimisations"] for r in runs)
evals = sum(r["force_evaluations_per_unit_strain"] for r in runs) * strain
events = sum(r["events"] for r in runs)
g = strain * len(runs)
print(f"| {n} | {scheme} | {len(runs)} | {wall:.1f} | {mins / g:.4g} | {evals / mins:.4g} | {wall / evals:.3g} | "
      f"{events / g:.4g} | {wall / max(events, 1):.3g} | {wall / g:.4g} |")
PY
  done
done
echo
echo "total wall time $(( $(date +%s) - start )) s (pre-shears included), strain $strain per run after a pre-shear of $pre"
