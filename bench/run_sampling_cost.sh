#!/usr/bin/env bash
# Cost of the dense energy series (issue 10's target, issue 28's input):
# output.sample_every = 10 against sample_every = 1000 from the same sheared
# N = 8192, phi = 0.66 3D state, affine remap, gammadot t0 = 2.5e-5, no
# frames (output.snapshot_every = 0), 2 threads, with OMP_WAIT_POLICY=passive
# and with the wait policy unset. The two runs alternate (dense, sparse,
# dense, ...), and the ratio is taken pair by pair: the median of those
# ratios is the figure (the machine's speed drifts between minutes).
# atom-steps/s is the run's own (the step loop: without reading the state,
# the start and the final checkpoint); the process's wall time, from
# /usr/bin/time, includes them.
# Writes a Markdown table.
#
# usage: bench/run_sampling_cost.sh [GRANFLOW_BINARY] > table.md
# env:   PAIRS (default 5), STEPS (default 20000), THREADS (default 2),
#        POLICIES (default "passive unset"),
#        STATE (default build/bench_states/md_state_d3_N8192_phi0.66.h5:
#        made on first use by granflow md itself, from a random start
#        sheared STATE_STEPS steps, default 140000, strain ~1, at the same
#        rate; any state file system.initial reads will do)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
pairs=${PAIRS:-5}
steps=${STEPS:-20000}
threads=${THREADS:-2}
state=${STATE:-$root/build/bench_states/md_state_d3_N8192_phi0.66.h5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
shear=(--set shear.rate=2.5e-5 --set "shear.scheme=\"affine-remap\"" --set md.skin=0.2)

if [ ! -f "$state" ]; then
  mkdir -p "$(dirname "$state")"
  "$gf" md --quiet --overwrite --threads "$threads" -o "$work/state.h5" --set system.dimension=3 \
    --set system.particles=8192 --set system.volume_fraction=0.66 "${shear[@]}" \
    --set md.steps="${STATE_STEPS:-140000}" --set output.snapshot_every=0 --set output.sample_every=1000 >/dev/null
  mv "$work/state.h5" "$state"
fi

run() {  # POLICY SAMPLE_EVERY TAG: prints "atom-steps/s wall-seconds"
  local out="$work/$3"
  local env_args=(env -u OMP_WAIT_POLICY)
  [ "$1" = unset ] || env_args+=(OMP_WAIT_POLICY="$1")
  "${env_args[@]}" /usr/bin/time -f %e -o "$out.time" "$gf" md --quiet --overwrite -o "$out.h5" \
    --summary-json "$out.json" --threads "$threads" --set "system.initial=\"$state\"" --set md.steps="$steps" \
    "${shear[@]}" --set output.snapshot_every=0 --set output.sample_every="$2" >/dev/null
  python3 -c "import json,sys; print('%.4g' % json.load(open(sys.argv[1]))['atom_steps_per_second'])" "$out.json"
  tail -n 1 "$out.time"
}

echo "Load before: $(cut -d' ' -f1-3 /proc/loadavg); N = 8192, $steps steps, $threads threads, $pairs pairs."
echo
echo "| OMP_WAIT_POLICY | atom-steps/s, sample_every = 10 | atom-steps/s, sample_every = 1000 | ratio of each pair | median ratio | process wall s, 10 / 1000 |"
echo "|---|---|---|---|---|---|"
for policy in ${POLICIES:-passive unset}; do
  dense=""; sparse=""; ratios=""; wd=""; ws=""
  for k in $(seq "$pairs"); do
    read -r d tdense < <(run "$policy" 10 "d$k" | paste -sd' ')
    read -r s tsparse < <(run "$policy" 1000 "s$k" | paste -sd' ')
    dense="$dense $d"; sparse="$sparse $s"; wd="$wd $tdense"; ws="$ws $tsparse"
    ratios="$ratios $(awk -v a="$d" -v b="$s" 'BEGIN{printf "%.3f", a/b}')"
  done
  echo "| $policy | $(echo $dense | median) | $(echo $sparse | median) | ${ratios# } | $(echo $ratios | median) | $(echo $wd | median) / $(echo $ws | median) |"
done
echo
echo "Load after: $(cut -d' ' -f1-3 /proc/loadavg)."
