#!/usr/bin/env bash
# AQS seconds per strain step on one thread against two, 3D, the default
# AQS settings (FIRE, dgamma = 1e-4, max|F_i| <= 1e-11) otherwise, from one
# state per N made once (a random start minimised and sheared by 10 steps),
# the two thread counts run in turn (1 2 1 2 ...), so a drift of the
# machine hits both. Speedup: the median over the pairs of t1 / t2. The
# load average before and after is printed under the table: on a busy
# machine two threads are chosen off (TeamSizeChoice) and the ratio says so.
#
# usage: bench/run_aqs_threads.sh [GRANFLOW_BINARY] > table.md
# env:   SIZES (default "1024 2048 4096 8192"), STEPS (strain steps per run,
#        default 20), REPS (pairs per N, default 3), STATES (folder keeping
#        the states between calls; default a temporary one)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
gf=${1:-$root/build/granflow}
steps=${STEPS:-20}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
states=${STATES:-$work}
mkdir -p "$states"

# seconds_per_step and mean force evaluations per step of one run.
run() {  # N THREADS
  "$gf" aqs --quiet --overwrite -o "$work/run.h5" --summary-json "$work/run.json" --threads "$2" \
    --set "system.initial=\"$states/state_$1.h5\"" --set aqs.strain="$(python3 -c "print($steps * 1e-4)")" \
    --set aqs.snapshot_every=0 >/dev/null
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print('%.6g %.1f' % (j['seconds_per_step'], j['mean_force_evaluations_per_step']))" "$work/run.json"
}

med() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
echo "| N | force evaluations / step | 1 thread s/step | 2 threads s/step | speedup (median of pairs) | pairs' speedups |"
echo "|---|---|---|---|---|---|"
for n in ${SIZES:-1024 2048 4096 8192}; do
  [ -f "$states/state_$n.h5" ] || "$gf" aqs --quiet --overwrite -o "$states/state_$n.h5" --threads 2 \
    --set system.particles="$n" --set aqs.strain=0.001 --set aqs.snapshot_every=0 >/dev/null
  one=(); two=(); ratio=(); evals=
  for _ in $(seq "${REPS:-3}"); do
    read -r t1 evals < <(run "$n" 1)
    read -r t2 _ < <(run "$n" 2)
    one+=("$t1"); two+=("$t2"); ratio+=("$(python3 -c "print('%.3f' % ($t1 / $t2))")")
  done
  echo "| $n | $evals | $(med "${one[@]}") | $(med "${two[@]}") | $(med "${ratio[@]}") | ${ratio[*]} |"
done
echo
echo "Load average (1, 5, 15 min) before: $load_before; after: $(cut -d' ' -f1-3 /proc/loadavg)."
