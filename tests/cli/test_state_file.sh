#!/usr/bin/env bash
# The state file decides what it can (issue 26): a run from a granflow file
# takes the file's dimension, particle count, volume fraction and size
# ratio when those keys are unset (and stores them in its config); given
# and disagreeing, each is a one-line error naming the key and the file.
# A run started so resumes without repeating them.
. "$(dirname "$0")/lib.sh" "$@"
PY=/usr/bin/python3
stored() {  # FILE KEY: the value of KEY in the run file's stored config
  $PY - "$1" "$2" <<'PYEOF'
import h5py, sys, tomllib
cfg = tomllib.loads(h5py.File(sys.argv[1])["granflow/provenance/config"][()].decode())
section, key = sys.argv[2].split(".")
print(cfg[section][key])
PYEOF
}

S2=(--set system.dimension=2 --set system.particles=64 --set system.volume_fraction=0.8 --set system.size_ratio=1.5
  --set md.steps=50 --set output.snapshot_every=0 --quiet --threads 2)
expect_ok make-2d md "${S2[@]}" -o state2d.h5 || { echo "cannot make the 2D state"; finish; }
FROM=(--set 'system.initial="state2d.h5"' --quiet --threads 2)

if expect_ok aqs-from-2d aqs "${FROM[@]}" --set aqs.strain=0.002 --set aqs.strain_step=1e-3 -o aqs2d.h5; then
  check "aqs: the file's dimension" test "$(stored aqs2d.h5 system.dimension)" = 2
  check "aqs: the file's particle count" test "$(stored aqs2d.h5 system.particles)" = 64
  check "aqs: the file's volume fraction" $PY -c "import sys; sys.exit(0 if abs(float('$(stored aqs2d.h5 system.volume_fraction)') - 0.8) < 1e-9 else 1)"
  check "aqs: the file's size ratio" $PY -c "import sys; sys.exit(0 if abs(float('$(stored aqs2d.h5 system.size_ratio)') - 1.5) < 1e-12 else 1)"
  check "aqs: a 2D run file" $PY -c "import h5py, sys; sys.exit(0 if h5py.File('aqs2d.h5')['particles/all/box'].attrs['dimension'] == 2 else 1)"
fi
expect_ok md-same-values md "${FROM[@]}" --set system.dimension=2 --set system.particles=64 \
  --set system.volume_fraction=0.8 --set md.steps=20 -o same.h5
expect_clean_error dimension-differs "system.dimension = 3 but 'state2d.h5' holds a 2D state" \
  aqs "${FROM[@]}" --set system.dimension=3 -o x.h5
expect_clean_error particles-differ "system.particles = 100 but 'state2d.h5' holds 64" \
  md "${FROM[@]}" --set system.particles=100 -o x.h5
expect_clean_error phi-differs "system.volume_fraction = 0.6 but 'state2d.h5' holds 0.8" \
  md "${FROM[@]}" --set system.volume_fraction=0.6 -o x.h5
expect_clean_error ratio-differs "system.size_ratio = 1.4 but 'state2d.h5' holds 1.5" \
  md "${FROM[@]}" --set system.size_ratio=1.4 -o x.h5
check "no output after the refusals" test ! -e x.h5

# Stopped by SIGTERM and resumed, without the state keys on either command line.
RUN=(md "${FROM[@]}" --set md.steps=400000 --set output.checkpoint_every=0.2 --set output.snapshot_every=0)
"$GRANFLOW" "${RUN[@]}" -o resumed.h5 >"$WORK/logs/stopped.out" 2>"$WORK/logs/stopped.err" &
pid=$!
sleep 1.5
kill -TERM $pid
wait $pid
check "stopped: exit 130" test $? -eq 130
if expect_ok resume "${RUN[@]}" -o resumed.h5 --resume; then
  check "resumed: still the file's 2D state" test "$(stored resumed.h5 system.dimension)" = 2
fi
finish
