#!/usr/bin/env bash
# Runs killed by SIGKILL (an OOM killer, a preemption, a wall-time limit):
# md runs are killed 3 times, aqs runs 20 times and aqs runs with the
# adaptive step (aqs.max_strain_step) 3 times, at moments drawn from a
# fixed seed. After every kill the run file opens in h5py and h5dump (HDF5
# keeps no "open for write" flag in the file format granflow writes, and
# the file is closed between writes), `--resume` continues from the last
# checkpoint, and the run resumed after all the kills ends bit for bit
# where the uninterrupted run ends.
. "$(dirname "$0")/lib.sh" "$@"
AQS="/usr/bin/python3 $CLI_DIR/check_aqs.py"
MD_KILLS=${GRANFLOW_MD_KILLS:-3}
AQS_KILLS=${GRANFLOW_AQS_KILLS:-20}
ADAPTIVE_KILLS=${GRANFLOW_ADAPTIVE_KILLS:-3}
RANDOM=12  # the kill moments are the same on every run of the test

# A relaxed start for md, shared by its runs (they skip the relaxation).
expect_ok prep md -c "$DATA/cli/small_3d.toml" --set shear.rate=0 --set md.steps=10 -o prep.h5 --threads 2 --quiet ||
  { echo "cannot prepare the initial state"; finish; }
MD=(md -c "$DATA/cli/small_3d.toml" --set "system.initial=\"$WORK/prep.h5\"" --set md.steps=60000
  --set output.checkpoint_every=0.1 --set output.sample_every=5 --set output.snapshot_every=0.5 --threads 2 --quiet)
AQ=(aqs --set system.particles=128 --set aqs.strain=0.4 --set aqs.strain_step=2e-4 --set aqs.snapshot_every=20
  --set output.checkpoint_every=0.1 --threads 2 --quiet)
# The adaptive step: moves of up to 8 strain steps, events bisected to 2e-4 / 32.
AD=("${AQ[@]}" --set aqs.strain=0.02 --set aqs.refine=true --set aqs.min_strain_step=6.25e-6 --set aqs.max_strain_step=1.6e-3)

opens_everywhere() {  # FILE WHAT
  check "$2: h5py opens $1 and reads its last frame" /usr/bin/python3 -c '
import h5py, sys
with h5py.File(sys.argv[1], "r") as f:
    f["/particles/all/position/value"][-1]' "$1"
  check "$2: h5dump opens $1" h5dump -H "$1"
}

# kill_and_resume NAME KILLS SAME_CHECK ARGS...: the reference, then KILLS
# killed runs (the first new, the others resumed), then a resume to the end.
kill_and_resume() {
  local name=$1 kills=$2 same=$3
  shift 3
  mkdir "$name" && cd "$name" || return 1
  expect_ok "$name-reference" "$@" -o ref.h5
  local k resume=()
  for k in $(seq 1 "$kills"); do
    "$GRANFLOW" "$@" -o run.h5 "${resume[@]}" >"$WORK/logs/$name-kill$k.out" 2>"$WORK/logs/$name-kill$k.err" &
    local pid=$!
    BG_PIDS="${BG_PIDS:-} $pid"
    [ "$k" = 1 ] && { wait_for_file run.checkpoint.h5 "$pid" 120 || note "$name: no checkpoint before the first kill"; }
    sleep "0.$((RANDOM % 6 + 2))$((RANDOM % 10))"
    kill -KILL "$pid" 2>/dev/null
    wait "$pid"
    local rc=$?
    [ "$rc" -eq 0 ] && { note "$name: kill $k came after the end"; break; }
    check "$name: kill $k ends the run by SIGKILL (exit $rc)" test "$rc" -eq 137
    opens_everywhere run.h5 "$name after kill $k"
    resume=(--resume)
  done
  expect_ok "$name-resume" "$@" -o run.h5 --resume
  opens_everywhere run.h5 "$name resumed"
  check "$name: resumed after $k kills == uninterrupted" $same run.h5 ref.h5
  cd "$WORK"
}

kill_and_resume md "$MD_KILLS" "$CHECK same" "${MD[@]}"
kill_and_resume aqs "$AQS_KILLS" "$AQS same" "${AQ[@]}"
kill_and_resume adaptive "$ADAPTIVE_KILLS" "$AQS same" "${AD[@]}"

# A run file the 1.10 format left flagged "open for write" by a killed
# writer (as granflow wrote them before): granflow still reads it.
h5repack --low=2 --high=2 md/run.h5 legacy.h5 || fail "h5repack cannot write the 1.10 format"
/usr/bin/python3 -c '
import h5py, os, signal, sys
f = h5py.File(sys.argv[1], "r+")
f.flush()
os.kill(os.getpid(), signal.SIGKILL)' legacy.h5 2>/dev/null
check "legacy: h5py refuses the flagged file (the finding reproduced)" \
  bash -c '! /usr/bin/python3 -c "import h5py, sys; h5py.File(sys.argv[1], \"r\")" legacy.h5 2>/dev/null'
expect_ok legacy-export export legacy.h5 -o legacy.xyz
finish
