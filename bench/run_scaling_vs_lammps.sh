#!/usr/bin/env bash
# The cost per atom-step against N of granflow and LAMMPS on one core, on the
# same states (phi = 0.66, gammadot t0 = 2.5e-5), one run at a time. Shows
# how much of the rise with N the reference engine shares. Writes Markdown.
#
# usage: bench/run_scaling_vs_lammps.sh [GRANFLOW_BINARY] > table.md
# env:   SIZES (1024 ... 262144), ATOM_STEPS (6.55e7 at every N), REPS (3
#        interleaved pairs; the medians are shown), STATES (a folder kept
#        between runs, default build/bench_states_scaling: LAMMPS makes each N's
#        state there with bench/lammps/in.state.lmp on first use, ~20 min in
#        all, most of it N = 131072 and 262144), STATE_ARGS (extra lmp
#        arguments for making states), LAMMPS_DECKS (default bench/lammps)
# Every state is made at its own N, not replicated: a replica is periodic
# with the small cell's period, and both engines then run it as fast as the
# small state (granflow at N = 16384: 19.7 ns per atom-step for 8 copies of
# 2048 particles, 25.1 for a state made at 16384; bench/RESULTS.md).
# Needs: lmp (apt-get install lammps).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
atom_steps=${ATOM_STEPS:-65536000}
reps=${REPS:-3}
sizes=${SIZES:-1024 4096 8192 16384 65536 131072 262144}
states=${STATES:-$root/build/bench_states_scaling}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/common.sh"
phi=0.66
state() { echo "$states/state_d3_N$1_phi$phi.data"; }
for n in $sizes; do lammps_state 3 "$n" $phi "$(state "$n")"; done

# ns per atom-step of LAMMPS's timed run.
lammps_ns() {  # N STEPS
  local log="$work/bench/lmp_$1.log"
  (cd "$work" && lmp -in in.shear.lmp -var data "$(state $1)" -var skin 0.2 -var nsteps "$2" -var warm_steps 200 \
      -log "$log" -screen none >/dev/null)
  local rate
  rate=$(lammps_atom_steps_per_second "$log" "$1")
  awk -v r="$rate" 'BEGIN{printf "%.1f", 1e9 / r}'
}
# ns per atom-step of granflow's shear run (set-up excluded).
granflow_ns() {  # N STEPS
  "$gf" md --quiet --overwrite -o "$work/gf.h5" --summary-json "$work/gf.json" --threads 1 \
      --set "system.initial=\"$(state $1)\"" --set md.steps="$2" --set md.skin=0.2 --set shear.rate=2.5e-5 \
      --set output.sample_every=1000 >/dev/null
  python3 -c "import json,sys; print('%.1f' % (1e9 / json.load(open(sys.argv[1]))['atom_steps_per_second']))" "$work/gf.json"
}

# Each engine's cost relative to its own at the first N shows how flat it is.
first=${sizes%% *}
echo "| N | steps | LAMMPS ns per atom-step | LAMMPS / its N = $first | granflow ns per atom-step | granflow / its N = $first | LAMMPS / granflow |"
echo "|---|---|---|---|---|---|---|"
l0=""; g0=""
for n in $sizes; do
  steps=$(( atom_steps / n ))
  l=""; g=""
  for _ in $(seq "$reps"); do l="$l $(lammps_ns $n $steps)"; g="$g $(granflow_ns $n $steps)"; done
  lm=$(echo $l | median); gm=$(echo $g | median)
  [ -n "$l0" ] || { l0=$lm; g0=$gm; }
  echo "| $n | $steps | $lm | $(awk -v a="$lm" -v b="$l0" 'BEGIN{printf "%.2f", a/b}') | $gm |" \
       "$(awk -v a="$gm" -v b="$g0" 'BEGIN{printf "%.2f", a/b}') | $(awk -v a="$lm" -v b="$gm" 'BEGIN{printf "%.2f", a/b}') |"
done
