#!/usr/bin/env bash
# Cost of the dense energy series: throughput with output.sample_every = 10
# against sample_every = 1000, same state, same threads, runs interleaved.
# Writes a Markdown table of medians and their ratio.
#
# usage: bench/run_sampling_cost.sh [GRANFLOW_BINARY] > table.md
# env:   REPS (default 3), STEPS_8192 (default 20000), STEPS_65536 (default 4000),
#        SIZES (default "8192 65536"), THREADS (default "1 2"),
#        STATES (default build/bench_states: LAMMPS makes the N = 8192 state
#        there with bench/lammps/in.state.lmp on first use; N = 65536 is its
#        2x2x2 replica), STATE_ARGS (extra lmp arguments for making it),
#        LAMMPS_DECKS (default bench/lammps)
# Needs: lmp (apt-get install lammps).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
reps=${REPS:-3}
states=${STATES:-$root/build/bench_states}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$root/bench/common.sh"
lammps_state 3 8192 0.66 "$states/state_d3_N8192_phi0.66.data"
cp "$states/state_d3_N8192_phi0.66.data" "$work/state_N8192_phi0.66.data"
python3 "$root/bench/replicate_data.py" "$work/state_N8192_phi0.66.data" "$work/state_N65536_phi0.66.data" 2

rate() {  # N THREADS STEPS SAMPLE_EVERY
  local out="$work/gf_$1_$2_$4"
  OMP_WAIT_POLICY=passive "$gf" md --quiet --overwrite -o "$out.h5" --summary-json "$out.json" --threads "$2" \
      --set "system.initial=\"$work/state_N$1_phi0.66.data\"" --set md.steps="$3" --set md.skin=0.2 \
      --set shear.rate=2.5e-5 --set shear.scheme='"affine-remap"' --set output.sample_every="$4" >/dev/null
  python3 -c "import json,sys; print('%.4g' % json.load(open(sys.argv[1]))['atom_steps_per_second'])" "$out.json"
}

echo "| N | threads | atom-steps/s, sample_every = 10 | atom-steps/s, sample_every = 1000 | ratio |"
echo "|---|---|---|---|---|"
for n in ${SIZES:-8192 65536}; do
  steps=$([ "$n" = 8192 ] && echo "${STEPS_8192:-20000}" || echo "${STEPS_65536:-4000}")
  for threads in ${THREADS:-1 2}; do
    dense=""; sparse=""
    for _ in $(seq "$reps"); do
      dense="$dense $(rate $n $threads $steps 10)"
      sparse="$sparse $(rate $n $threads $steps 1000)"
    done
    d=$(echo $dense | median); s=$(echo $sparse | median)
    echo "| $n | $threads | $d | $s | $(awk -v a="$d" -v b="$s" 'BEGIN{printf "%.3f", a/b}') |"
  done
done
