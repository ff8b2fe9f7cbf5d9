#!/usr/bin/env bash
# A run that goes non-finite must stop with a message naming the step and
# the particle, exit non-zero without crashing, and keep the last (good)
# checkpoint: a checkpoint it leaves must be finite, and a checkpoint the
# message says is kept must exist. Provoked with an XYZ initial state in
# which two particles sit at exactly the same position (r = 0 -> NaN), and
# with one whose kinetic energy overflows (a velocity of 1e300).
. "$(dirname "$0")/lib.sh" "$@"

SMALL_TOML=$DATA/cli/small_3d.toml
mkdir prep && cd prep || exit 1
expect_ok prep md -c "$SMALL_TOML" --set shear.rate=0 --set md.steps=1 -o prep.h5 --threads 2 --quiet &&
  expect_ok export export prep.h5 -o state.xyz || { echo "cannot prepare the initial state"; finish; }
# Particle 1 (line 4) moved onto particle 0 (line 3); species, velocity, radius kept.
awk 'NR == 3 { x = $2; y = $3; z = $4 } NR == 4 { $2 = x; $3 = y; $4 = z } { print }' state.xyz >coincident.xyz
awk 'NR == 3 { $5 = "1e300" } { print }' state.xyz >fast.xyz
cd "$WORK" || exit 1
check "the coincident state has particles 0 and 1 at one position" \
  test "$(sed -n 3p prep/coincident.xyz | cut -d' ' -f2-4)" = "$(sed -n 4p prep/coincident.xyz | cut -d' ' -f2-4)"

RUN=(-c "$SMALL_TOML" --set shear.rate=0.01 --set md.steps=2000 --threads 2)

# checks_nonfinite LABEL: the latest run stopped as non-finite, cleanly.
checks_nonfinite() {
  local label=$1
  CHECKS=$((CHECKS + 1))
  if [ "$RC" -eq 0 ]; then
    fail "$label: the run exited 0 (expected a stop as non-finite)"
    show_logs
    return 1
  fi
  check "$label: exit code in 1..127 (got $RC)" test "$RC" -ge 1 -a "$RC" -lt 128
  no_crash_in "$ERR" "$label"
  local msg
  msg=$(grep -i 'non-finite\|nan\|inf' "$ERR" | tail -n 1)
  echo "  $label: exit $RC: $msg"
  check "$label: the message names the step" grep -Eqi 'non-finite.* step [0-9]+' "$ERR"
  check "$label: the message names the particle" grep -Eqi 'particle [0-9]+' "$ERR"
  check "$label: one error line on stderr (got $(grep -c . "$ERR"))" test "$(grep -c . "$ERR")" -eq 1
  check "$label: no summary on stdout" test ! -s "$OUT"
  check "$label: no .tmp file left" test -z "$(find . -name '*.tmp')"
  local kept
  kept=$(sed -n "s/.*checkpoint '\([^']*\)' is kept.*/\1/p" "$ERR" | head -n 1)
  if [ -n "$kept" ]; then
    check "$label: the checkpoint the message says is kept ('$kept') exists" test -f "$kept"
  fi
  local c
  for c in *.checkpoint.h5; do
    [ -f "$c" ] || continue
    check "$label: the kept checkpoint $c holds a finite state" $CHECK finite "$c"
  done
  return 0
}

# 1. Coincident particles, checked every step, no periodic checkpoint.
mkdir every && cd every || exit 1
run_gf every-step md "${RUN[@]}" --set 'system.initial="../prep/coincident.xyz"' --set output.sample_every=1 \
  --set output.checkpoint_every=0 -o nf.h5 --quiet
if checks_nonfinite every-step; then
  step=$(sed -n 's/.*at step \([0-9]*\).*/\1/p' "$ERR")
  particle=$(sed -n 's/.*particle \([0-9]*\).*/\1/p' "$ERR")
  check "every-step: stopped at the first steps (step $step)" test "${step:-99}" -le 1
  case "$particle" in
    0 | 1) ;;
    *) note "every-step: the message names particle $particle, not one of the coincident particles 0 and 1" ;;
  esac
fi
cd "$WORK" || exit 1

# 2. Coincident particles, the default checks (every sample_every = 100
#    steps), a checkpoint after nearly every step.
mkdir often && cd often || exit 1
run_gf often md "${RUN[@]}" --set 'system.initial="../prep/coincident.xyz"' --set output.checkpoint_every=0.001 --set output.sample_every=100 \
  -o nf.h5 --quiet
if checks_nonfinite often; then
  if [ -f nf.checkpoint.h5 ]; then
    at=$(/usr/bin/python3 -c 'import h5py; print(h5py.File("nf.checkpoint.h5")["/granflow/checkpoint"].attrs["step"])')
    step=$(sed -n 's/.*at step \([0-9]*\).*/\1/p' "$ERR")
    note "often: stopped at step $step; checkpoint kept at step $at"
  fi
fi
cd "$WORK" || exit 1

# 3. A velocity of 1e300: the kinetic energy (and the pressure) overflow to
#    inf. Refusing the state or stopping as non-finite are both fine;
#    finishing with exit 0 and inf in the run file is not.
mkdir fast && cd fast || exit 1
run_gf fast md "${RUN[@]}" --set 'system.initial="../prep/fast.xyz"' --set md.steps=200 --set output.sample_every=10 \
  -o fast.h5 --quiet
CHECKS=$((CHECKS + 1))
if [ "$RC" -eq 0 ]; then
  if ! /usr/bin/python3 -c '
import h5py, numpy as np, sys
s = h5py.File("fast.h5")["/granflow/series"]
bad = [k for k in s.keys() if not np.all(np.isfinite(s[k][()]))]
print("  non-finite series:", ", ".join(bad)) if bad else None
sys.exit(1 if bad else 0)'; then
    fail "fast: the run exited 0 although its series went non-finite (kinetic energy overflow)"
  fi
else
  echo "  fast: exit $RC: $(tail -n 1 "$ERR")"
  check "fast: exit code in 1..127 (got $RC)" test "$RC" -lt 128
  check "fast: one line on stderr" test "$(grep -c . "$ERR")" -eq 1
  no_crash_in "$ERR" fast
  # refused as input (naming the file), or stopped naming the step and the particle
  check "fast: the message names the state file, or the step and the particle" \
    grep -Eq "fast\.xyz|step [0-9]+.*particle [0-9]+" "$ERR"
fi
cd "$WORK" || exit 1

# 4. AQS from the coincident state: the engine's own NonFiniteError (from a
#    pair-list rebuild or the minimiser) reaches main as itself: exit 4
#    (non-finite), one line, not the generic exit 1.
mkdir aqs && cd aqs || exit 1
run_gf aqs aqs -c "$SMALL_TOML" --set 'system.initial="../prep/coincident.xyz"' --set aqs.strain=4e-4 \
  --set aqs.strain_step=2e-4 --threads 2 -o nf.h5 --quiet
echo "  aqs: exit $RC: $(tail -n 1 "$ERR")"
check "aqs: exit code 4 (non-finite; got $RC)" test "$RC" -eq 4
check "aqs: one line on stderr" test "$(grep -c . "$ERR")" -eq 1
check "aqs: the message says non-finite" grep -Eqi 'non[-_]finite' "$ERR"
no_crash_in "$ERR" aqs
cd "$WORK" || exit 1

finish
