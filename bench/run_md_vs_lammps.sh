#!/usr/bin/env bash
# Sheared-MD throughput of granflow and LAMMPS, side by side, same machine,
# same states, same cores, one run at a time. Writes a Markdown table.
#
# usage: bench/run_md_vs_lammps.sh [GRANFLOW_BINARY] > table.md
# env:   DIM (3, or 2 for disks), REPS (3),
#        SIZES ("8192 65536"), PHIS ("0.64 0.66" in 3D, "0.84" in 2D),
#        STEPS_8192 (5000), STEPS_65536 (1000),
#        STATES (a folder kept between runs, default build/bench_states, where
#        LAMMPS makes the states with bench/lammps/in.state.lmp on first use:
#        ~3 min for each 3D N = 65536 state, ~1 min for each 2D state),
#        STATE_ARGS (extra lmp arguments for making states), LAMMPS_DECKS
#        (default bench/lammps; bench/common.sh says what it must hold).
# Every state is made at its own N: a replica of a small state is periodic,
# which both engines run faster than a state made at that N (at N = 65536,
# phi = 0.66, granflow 4.0e7 against 3.6e7 atom-steps/s, LAMMPS 5.3e6
# against 4.7e6; bench/RESULTS.md, stop 14).
# Needs: lmp and mpirun (apt-get install lammps openmpi-bin).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
reps=${REPS:-3}
dim=${DIM:-3}
sizes=${SIZES:-8192 65536}
states=${STATES:-$root/build/bench_states}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/common.sh"
if [ "$dim" = 3 ]; then phis=${PHIS:-0.64 0.66}; else phis=${PHIS:-0.84}; fi
prefix=state_d$dim
for phi in $phis; do
  for n in $sizes; do
    s=$states/${prefix}_N${n}_phi$phi.data
    lammps_state "$dim" "$n" "$phi" "$s"
    cp "$s" "$work/states/${prefix}_N${n}_phi$phi.data"
  done
done

# LAMMPS: timesteps/s of the timed run (its "Performance" line) times N.
lammps_rate() {  # N PHI NP STEPS
  local log="$work/bench/lmp_$1_$2_$3.log"
  local cmd=(lmp -in in.shear.lmp -var dim "$dim" -var data "states/${prefix}_N$1_phi$2.data" -var skin 0.2
             -var nsteps "$4" -var warm_steps 200 -log "$log" -screen none)
  if [ "$3" = 1 ]; then (cd "$work" && "${cmd[@]}" >/dev/null)
  else (cd "$work" && mpirun -np "$3" --allow-run-as-root --oversubscribe "${cmd[@]}" >/dev/null); fi
  lammps_atom_steps_per_second "$log" "$1"
}

# granflow: atom_steps_per_second of the shear run (set-up excluded), and peak RSS.
granflow_rate() {  # N PHI THREADS STEPS
  local out="$work/gf_$1_$2_$3"
  /usr/bin/time -f "%M" -o "$out.rss" "$gf" md --quiet --overwrite -o "$out.h5" --summary-json "$out.json" \
      --threads "$3" --set system.dimension="$dim" --set "system.initial=\"$work/states/${prefix}_N$1_phi$2.data\"" --set md.steps="$4" \
      --set md.skin=0.2 --set shear.rate=2.5e-5 --set output.sample_every=1000 >/dev/null
  python3 -c "import json,sys; print('%.4g' % json.load(open(sys.argv[1]))['atom_steps_per_second'])" "$out.json"
}

# ratio: of the two medians; paired ratios: granflow over LAMMPS in each
# back-to-back pair, their median and range (a pair shares the machine's
# state of the moment, so drifts of the machine cancel in it).
echo "| N | phi | cores | LAMMPS atom-steps/s | granflow atom-steps/s | ratio | paired ratios: median (min-max) | granflow peak RSS (bytes/particle) |"
echo "|---|---|---|---|---|---|---|---|"
for n in $sizes; do
  steps=$([ "$n" = 8192 ] && echo "${STEPS_8192:-5000}" || echo "${STEPS_65536:-1000}")
  for phi in $phis; do
    for cores in 1 2; do
      l=""; g=""; pairs=""
      for _ in $(seq "$reps"); do  # interleaved, so drifts of the machine hit both
        lr=$(lammps_rate $n $phi $cores $steps); gr=$(granflow_rate $n $phi $cores $steps)
        l="$l $lr"; g="$g $gr"; pairs="$pairs $(awk -v a="$gr" -v b="$lr" 'BEGIN{printf "%.4f", a/b}')"
      done
      lm=$(echo $l | median); gm=$(echo $g | median)
      pm=$(echo $pairs | median); prange=$(echo $pairs | tr ' ' '\n' | sort -g | awk 'NR==1{lo=$1} {hi=$1} END{printf "%.2f-%.2f", lo, hi}')
      rss=$(cat "$work/gf_${n}_${phi}_${cores}.rss")
      echo "| $n | $phi | $cores | $lm | $gm | $(awk -v a="$gm" -v b="$lm" 'BEGIN{printf "%.2f", a/b}') | $(printf "%.2f" "$pm") ($prange) | $(awk -v k="$rss" -v n="$n" 'BEGIN{printf "%.0f", k*1024/n}') |"
    done
  done
done
