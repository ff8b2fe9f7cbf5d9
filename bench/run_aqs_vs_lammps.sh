#!/usr/bin/env bash
# AQS seconds and force evaluations per step, granflow against LAMMPS, from
# the same jammed state (bench/lammps/in.aqs.lmp makes it and writes it;
# granflow reads that data file), phi = 0.66, dgamma = 1e-4, both held to the 2-norm
# of the whole force vector <= 1e-10 (LAMMPS's ftol), interleaved.
#
# usage: bench/run_aqs_vs_lammps.sh [GRANFLOW_BINARY] > table.md
# env:   SIZES (default "1024 4096"),
#        STEPS (AQS steps per run, default 20), CORES (default "1 2"),
#        WAIT (OMP_WAIT_POLICY of granflow: active (default) or passive),
#        REPS (interleaved repetitions of each cell, median taken; default 1),
#        LAMMPS_DECKS (default bench/lammps)
# Needs: lmp and mpirun (apt-get install lammps openmpi-bin).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
steps=${STEPS:-20}
# OpenMP's wait policy for granflow: "active" (threads spin at barriers, as
# on a dedicated node) or "passive" (they sleep: fair on a shared machine,
# but each sleeping barrier costs ~35 us on a VM).
wait=${WAIT:-active}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/common.sh"
(cd "$work" && python3 harmonic_table.py harmonic.table)

lammps() {  # N STYLE NP -> "seconds_per_step evaluations_per_step"
  local tag=N$1_$2_np$3 cmd=(lmp -in in.aqs.lmp -var N "$1" -var minstyle "$2" -var nstep "$steps" -var tag "N$1_$2_np$3"
    -log "aqs/log_N$1_$2_np$3.lammps" -screen none)
  if [ "$3" = 1 ]; then (cd "$work" && "${cmd[@]}" >/dev/null)
  else (cd "$work" && mpirun -np "$3" --allow-run-as-root --oversubscribe "${cmd[@]}" >/dev/null); fi
  (cd "$work" && python3 - "$tag" <<'PY'
import re, sys
tag = sys.argv[1]
txt = open(f"aqs/log_{tag}.lammps").read()
ev = [int(b) for a, b in re.findall(r"Iterations, force evaluations = (\d+) (\d+)", txt)][1:]
w = [float(x) for x in open(f"aqs/walltime_{tag}.txt").read().split()]
print("%.4g %.0f" % ((w[1] - w[0]) / len(ev), sum(ev) / len(ev)))
PY
  )
}

granflow() {  # N MINIMISER THREADS -> "seconds_per_step evaluations_per_step"
  local out="$work/gf_$1_$2_$3"
  OMP_WAIT_POLICY=$wait "$gf" aqs --quiet --overwrite -o "$out.h5" --summary-json "$out.json" --threads "$3" \
    --set "system.initial=\"$work/aqs/jammed_N$1_fire_np1.data\"" --set aqs.strain=$(python3 -c "print($steps * 1e-4)") \
    --set aqs.strain_step=1e-4 --set aqs.force_norm='"two"' --set minimise.force_tolerance=1e-10 --set md.skin=0.2 \
    --set aqs.minimiser="\"$2\"" --set aqs.snapshot_every=0 >/dev/null
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print('%.4g %.0f' % (j['seconds_per_step'], j['mean_force_evaluations_per_step']))" "$out.json"
}

echo "| N | cores | LAMMPS fire s/step (evals) | LAMMPS cg s/step (evals) | granflow fire s/step (evals) | granflow lbfgs s/step (evals) | fire vs fire | fastest vs fastest |"
echo "|---|---|---|---|---|---|---|---|"
# The median of the "seconds evaluations" pairs given (by seconds).
median_pair() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$0} END{print a[int((NR+1)/2)]}'; }

for n in ${SIZES:-1024 4096}; do
  for c in ${CORES:-1 2}; do
    lfs_all=(); lcs_all=(); gfs_all=(); gls_all=()
    for _ in $(seq "${REPS:-1}"); do  # interleaved, so drifts of the machine hit all four
      lfs_all+=("$(lammps "$n" fire "$c")"); lcs_all+=("$(lammps "$n" cg "$c")")
      [ -f "$work/aqs/jammed_N${n}_fire_np1.data" ] || cp "$work/aqs/jammed_N${n}_fire_np$c.data" "$work/aqs/jammed_N${n}_fire_np1.data"
      gfs_all+=("$(granflow "$n" fire "$c")"); gls_all+=("$(granflow "$n" lbfgs "$c")")
    done
    lf=$(median_pair "${lfs_all[@]}"); lc=$(median_pair "${lcs_all[@]}")
    gfire=$(median_pair "${gfs_all[@]}"); glb=$(median_pair "${gls_all[@]}")
    set -- $lf; lfs=$1; lfe=$2; set -- $lc; lcs=$1; lce=$2; set -- $gfire; gfs=$1; gfe=$2; set -- $glb; gls=$1; gle=$2
    best_l=$(python3 -c "print(min($lfs, $lcs))"); best_g=$(python3 -c "print(min($gfs, $gls))")
    echo "| $n | $c | $lfs ($lfe) | $lcs ($lce) | $gfs ($gfe) | $gls ($gle) | $(python3 -c "print('%.2f' % ($lfs / $gfs))") | $(python3 -c "print('%.2f' % ($best_l / $best_g))") |"
  done
done
