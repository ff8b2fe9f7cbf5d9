#!/usr/bin/env bash
# The built-in default run: `granflow md -o OUT --summary-json S.json` with
# no other option (3D, N = 4096, phi = 0.66, strain 2). It must finish with
# exit 0 and a summary; the summary JSON must hold the throughput and the
# steady-state means with their errors; the run file must have the full
# H5MD layout. The README promises about a minute on 2 cores; the run is
# stopped (SIGINT) after GRANFLOW_DEFAULT_RUN_LIMIT seconds (default 540,
# under ctest's 600 s timeout) and that counts as a failure.
. "$(dirname "$0")/lib.sh" "$@"

LIMIT=${GRANFLOW_DEFAULT_RUN_LIMIT:-540}
start=$(date +%s.%N)
timeout -s INT -k 30 "$LIMIT" "$GRANFLOW" md -o default.h5 --summary-json default.json \
  >logs/default.out 2>logs/default.err
RC=$?
OUT=logs/default.out
ERR=logs/default.err
took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
echo "default run: exit $RC after ${took} s"
grep -m1 'relaxed' "$ERR" | sed 's/^/  /'

CHECKS=$((CHECKS + 1))
if [ "$RC" -eq 124 ] || [ "$RC" -eq 130 ]; then
  fail "the default run did not finish within ${LIMIT} s (README: about a minute on 2 cores); last progress: $(grep 'md:\|relax:' "$ERR" | tail -n1)"
  finish
elif [ "$RC" -ne 0 ]; then
  fail "the default run exited $RC"
  show_logs
  finish
fi
no_crash_in "$ERR" default

# The summary on stdout.
check "summary names the run (3D, N = 4096, phi = 0.66)" grep -q 'granflow md: 3D, N = 4096, phi = 0.66' "$OUT"
check "summary gives the throughput" grep -Eq '[0-9]+ steps in .* atom-steps/s' "$OUT"
check "summary gives the steady-state stress" grep -q 'shear stress sigma = ' "$OUT"
check "summary gives the steady-state pressure" grep -q 'pressure p *= ' "$OUT"
check "summary gives the steady-state coordination" grep -q 'coordination Z *= ' "$OUT"
check "summary names the run file" grep -q 'run file: default.h5' "$OUT"
if grep -q 'no steady-state means' "$OUT"; then fail "the default run has no steady-state samples"; fi

# The summary JSON: throughput, steps, means and their errors.
check "summary JSON default.json exists" test -s default.json
check "summary JSON has the required keys and finite steady-state means" $CHECK summary default.json --steady
steps=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open("default.json"))["steps"])' 2>/dev/null)
check "summary JSON reports the default's particle count and dimension" /usr/bin/python3 -c '
import json, sys
j = json.load(open("default.json"))
ok = j.get("particles") == 4096 and j.get("dimension") == 3 and abs(j.get("volume_fraction", 0) - 0.66) < 1e-6
sys.exit(0 if ok else 1)'

# The run file: H5MD layout, box, observables, series, provenance; the last
# frame is the run's last step.
check "run file layout (3D, N = 4096, last frame at step $steps)" \
  $CHECK layout default.h5 --dim 3 --particles 4096 --last-step "${steps:-0}"
check "checkpoint written at the end of the run" test -f default.checkpoint.h5
check "no temporary file left" test -z "$(find . -name '*.tmp')"
check "run file reaches the default strain 2" /usr/bin/python3 -c '
import h5py, sys
f = h5py.File("default.h5", "r")
s = f["/observables/strain/value"][-1]
sys.exit(0 if abs(s - 2.0) < 1e-3 else 1)'

if awk -v t="$took" 'BEGIN { exit !(t > 120) }'; then
  note "the default run took ${took} s; the README says about a minute on 2 cores"
fi
finish
