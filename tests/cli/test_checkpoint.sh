#!/usr/bin/env bash
# Checkpoints and --resume. A run with a small output.checkpoint_every is
# stopped mid-run by SIGINT (and, separately, SIGTERM): exit code 130, a
# RUN.checkpoint.h5 and no .tmp left. Resuming with another config fails,
# names the differing key and changes no file. `--resume` finishes the run,
# and its last frame and series equal bit for bit those of an uninterrupted
# run of the same config with the same --threads. A signal during the
# initial relaxation exits 130 and writes nothing.
. "$(dirname "$0")/lib.sh" "$@"

SMALL_TOML=$DATA/cli/small_3d.toml
STEPS=${GRANFLOW_CHECKPOINT_STEPS:-60000}  # over 1 s here: the signal comes 0.1 s after the first checkpoint (0.2 s)

# A relaxed start, shared by every run below (so they skip the relaxation).
mkdir prep && cd prep || exit 1
expect_ok prep md -c "$SMALL_TOML" --set shear.rate=0 --set md.steps=10 -o prep.h5 --threads 2 --quiet ||
  { echo "cannot prepare the initial state"; finish; }
cd "$WORK" || exit 1
CFG=(-c "$SMALL_TOML" --set "system.initial=\"$WORK/prep/prep.h5\"" --set md.steps="$STEPS"
  --set output.checkpoint_every=0.2 --set output.sample_every=5 --set output.snapshot_every=0.5
  --threads 2)

# The uninterrupted reference.
mkdir ref && cd ref || exit 1
expect_ok reference md "${CFG[@]}" -o run.h5 --quiet
check "reference: layout, last frame at step $STEPS" $CHECK layout run.h5 --particles 512 --last-step "$STEPS"
cd "$WORK" || exit 1

ckpt_step() {
  /usr/bin/python3 -c 'import h5py, sys; print(h5py.File(sys.argv[1])["/granflow/checkpoint"].attrs["step"])' "$1"
}

# interrupt_and_resume SIGNAL NUMBER: one interrupted + resumed run in ./SIGNAL
interrupt_and_resume() {
  local sig=$1 num=$2 dir=$1
  mkdir "$dir" && cd "$dir" || return 1
  "$GRANFLOW" md "${CFG[@]}" -o run.h5 >"$WORK/logs/$sig.out" 2>"$WORK/logs/$sig.err" &
  local pid=$!
  BG_PIDS="${BG_PIDS:-} $pid"
  # The checkpoint appears only during the shear run (after 0.2 s of it).
  wait_for_file run.checkpoint.h5 "$pid" 120
  local waited=$?
  sleep 0.1
  kill -"$sig" "$pid" 2>/dev/null
  wait "$pid"
  local rc=$?
  OUT="$WORK/logs/$sig.out"
  ERR="$WORK/logs/$sig.err"
  CHECKS=$((CHECKS + 1))
  if [ "$waited" -ne 0 ]; then
    fail "$sig: no checkpoint appeared while the run was going (wait status $waited, exit $rc)"
    show_logs
    cd "$WORK"
    return 1
  fi
  if [ "$rc" -eq 0 ]; then
    fail "$sig: the run finished before the signal; raise GRANFLOW_CHECKPOINT_STEPS (now $STEPS)"
    cd "$WORK"
    return 1
  fi
  check "$sig: exit code 130 after SIG$sig (got $rc)" test "$rc" -eq 130
  no_crash_in "$ERR" "$sig"
  check "$sig: stderr says the run stopped by signal $num and wrote the checkpoint" \
    grep -q "stopped by signal $num at step .*checkpoint 'run.checkpoint.h5' written" "$ERR"
  check "$sig: checkpoint run.checkpoint.h5 exists" test -f run.checkpoint.h5
  check "$sig: run file run.h5 exists" test -f run.h5
  check "$sig: no .tmp file left ($(ls))" test -z "$(find . -name '*.tmp')"
  check "$sig: no summary printed for a stopped run" test ! -s "$OUT"
  check "$sig: the checkpoint is finite" $CHECK finite run.checkpoint.h5
  local at
  at=$(ckpt_step run.checkpoint.h5)
  check "$sig: stopped mid-run (checkpoint at step $at of $STEPS)" test "${at:-0}" -gt 0 -a "${at:-0}" -lt "$STEPS"

  # Another config must be refused, naming the key, changing no file.
  expect_clean_error "$sig-resume-rate" 'shear\.rate' md "${CFG[@]}" --set shear.rate=0.02 -o run.h5 --resume --quiet
  expect_clean_error "$sig-resume-steps" 'md\.steps' md "${CFG[@]}" --set md.steps=$((STEPS + 100)) -o run.h5 --resume --quiet
  expect_clean_error "$sig-resume-overwrite" 'resume.*overwrite|overwrite.*resume' md "${CFG[@]}" -o run.h5 --resume --overwrite --quiet
  # Neither a new run over it.
  expect_clean_error "$sig-no-overwrite" 'run\.h5|run\.checkpoint\.h5' md "${CFG[@]}" -o run.h5 --quiet

  # --resume finishes the run: bit-for-bit the uninterrupted trajectory.
  if expect_ok "$sig-resume" md "${CFG[@]}" -o run.h5 --resume --quiet --summary-json resumed.json; then
    check "$sig: resumed run prints a summary" grep -q 'granflow md: 3D, N = 512' "$OUT"
    check "$sig: resumed run file layout, last frame at step $STEPS" $CHECK layout run.h5 --particles 512 --last-step "$STEPS"
    check "$sig: resumed run ran the remaining $((STEPS - at)) steps" /usr/bin/python3 -c '
import json, sys; sys.exit(0 if json.load(open("resumed.json"))["steps"] == int(sys.argv[1]) else 1)' $((STEPS - at))
    check "$sig: resumed == uninterrupted (last frame position/velocity, series, observables)" \
      $CHECK same run.h5 ../ref/run.h5
    check "$sig: series sampled every 5 steps without gap or repeat" $CHECK series-steps run.h5 5 "$STEPS" 5
    check "$sig: checkpoint at the end is at step $STEPS" test "$(ckpt_step run.checkpoint.h5)" = "$STEPS"
    check "$sig: no .tmp file left" test -z "$(find . -name '*.tmp')"
  fi
  cd "$WORK"
}

interrupt_and_resume INT 2
interrupt_and_resume TERM 15

# A signal during the initial relaxation (a random start relaxed to a tiny
# K/N takes long), and during the energy minimisation of a random start
# (FIRE takes over 10 s at N = 16384 here, 0.8 s at 4096): exit 130, nothing written.
stopped_before_output relaxation 'initial relaxation; nothing was written' \
  md -c "$SMALL_TOML" --set packing.relax_kinetic_energy=1e-30 -o run.h5 --threads 2
stopped_before_output minimisation 'initial relaxation; nothing was written' \
  md -c "$SMALL_TOML" --set system.particles=16384 --set 'packing.relax="minimise"' -o run.h5 --threads 2

finish
