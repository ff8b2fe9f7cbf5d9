# Shared helpers for the granflow CLI tests. Source it from a test script:
#   . "$(dirname "$0")/lib.sh" "$@"
# It expects the arguments PATH_TO_GRANFLOW TESTS_DATA_DIR, makes a fresh
# work directory ($WORK, removed on exit unless KEEP_CLI_TMP=1), and
# provides check helpers. Every failed check is printed and counted; call
# `finish` at the end, which exits non-zero if any check failed.

set -u

if [ $# -lt 2 ]; then
  echo "usage: bash $0 PATH_TO_GRANFLOW TESTS_DATA_DIR" >&2
  exit 2
fi
GRANFLOW=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
DATA=$(cd "$2" && pwd)
CLI_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CHECK="/usr/bin/python3 $CLI_DIR/check_run.py"   # the system python has h5py
TEST_NAME=$(basename "$0" .sh)

if [ ! -x "$GRANFLOW" ]; then
  echo "FAIL: granflow binary '$GRANFLOW' is not executable" >&2
  exit 1
fi
if ! /usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null; then
  echo "FAIL: /usr/bin/python3 has no h5py/numpy (apt-get install python3-h5py)" >&2
  exit 1
fi

# Idle OpenMP threads sleep rather than spin (as ctest sets for these tests):
# on shared, oversubscribed cores spinning slows the runs down many times.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}

WORK=$(mktemp -d "${TMPDIR:-/tmp}/granflow_${TEST_NAME}.XXXXXX")
cleanup() {
  # Leftover background runs of this script only (their pids are ours).
  for pid in ${BG_PIDS:-}; do kill -KILL "$pid" 2>/dev/null; done
  if [ "${KEEP_CLI_TMP:-0}" = 1 ]; then echo "kept $WORK"; else rm -rf "$WORK"; fi
}
trap cleanup EXIT
cd "$WORK" || exit 1

FAILURES=0
CHECKS=0
SUITE_START=$(date +%s)

fail() {
  FAILURES=$((FAILURES + 1))
  echo "FAIL: $*"
}
pass() {
  CHECKS=$((CHECKS + 1))
  [ "${VERBOSE_CLI:-0}" = 1 ] && echo "ok: $*"
  return 0
}
note() { echo "note: $*"; }

# check DESCRIPTION COMMAND...: the command must succeed.
check() {
  local what=$1
  shift
  CHECKS=$((CHECKS + 1))
  if "$@"; then return 0; fi
  fail "$what"
  return 1
}

finish() {
  local took=$(($(date +%s) - SUITE_START))
  if [ "$FAILURES" -eq 0 ]; then
    echo "PASS: $TEST_NAME ($CHECKS checks, ${took} s)"
    exit 0
  fi
  echo "$TEST_NAME: $FAILURES of $CHECKS checks FAILED (${took} s)"
  exit 1
}

# Options that make a run small and quick: N = 512, a loose relaxation.
SMALL=(--set system.particles=512 --set packing.relax_kinetic_energy=1e-4 --threads 2 --quiet)

# run_gf LABEL ARGS...: runs granflow, stdout -> LABEL.out, stderr -> LABEL.err
# in $WORK/logs, sets RC. Never fails by itself.
mkdir -p "$WORK/logs"
run_gf() {
  local label=$1
  shift
  "$GRANFLOW" "$@" >"$WORK/logs/$label.out" 2>"$WORK/logs/$label.err"
  RC=$?
  OUT="$WORK/logs/$label.out"
  ERR="$WORK/logs/$label.err"
}

# show_logs: the last lines of the latest run's output, for a failure.
show_logs() {
  echo "  --- stdout ($OUT):"
  tail -n 8 "$OUT" | sed 's/^/  | /'
  echo "  --- stderr ($ERR):"
  tail -n 8 "$ERR" | sed 's/^/  | /'
}

# expect_ok LABEL ARGS...: granflow must exit 0.
expect_ok() {
  local label=$1
  shift
  run_gf "$label" "$@"
  CHECKS=$((CHECKS + 1))
  if [ "$RC" -ne 0 ]; then
    fail "$label: granflow $* exited $RC, expected 0"
    show_logs
    return 1
  fi
  return 0
}

# no_crash_in FILE LABEL: no sign of a crash or an uncaught exception.
no_crash_in() {
  if grep -Eqi 'terminate called|Segmentation|core dumped|Aborted|AddressSanitizer|std::|what\(\)|HDF5-DIAG' "$1"; then
    fail "$2: crash / uncaught exception / library noise in output: $(grep -Eim1 'terminate called|Segmentation|core dumped|Aborted|AddressSanitizer|std::|what\(\)|HDF5-DIAG' "$1")"
    return 1
  fi
  return 0
}

# stopped_before_output LABEL PATTERN ARGS...: granflow ARGS, run in a new
# directory LABEL and sent SIGINT after 1.5 s, while it still prepares its
# start, must exit 130 with a line matching PATTERN on stderr, no crash and
# no file written.
stopped_before_output() {
  local label=$1 pattern=$2 pid rc
  shift 2
  mkdir "$WORK/$label" && cd "$WORK/$label" || exit 1
  "$GRANFLOW" "$@" >"$WORK/logs/$label.out" 2>"$WORK/logs/$label.err" &
  pid=$!
  BG_PIDS="${BG_PIDS:-} $pid"
  sleep 1.5
  kill -INT "$pid" 2>/dev/null
  wait "$pid"
  rc=$?
  check "$label: exit code 130 after SIGINT (got $rc)" test "$rc" -eq 130
  check "$label: says nothing was written" grep -Eq "$pattern" "$WORK/logs/$label.err"
  check "$label: no file written ($(ls))" test -z "$(ls)"
  no_crash_in "$WORK/logs/$label.err" "$label"
  cd "$WORK" || exit 1
}

# snapshot DIR: every file and directory under DIR (except logs/) with its
# type, size, mode and mtime, and every file's checksum.
snapshot() {
  (cd "$1" && find . -path ./logs -prune -o -printf '%p %y %s %m %T@\n' | LC_ALL=C sort &&
    find . -path ./logs -prune -o -type f -readable -print0 | LC_ALL=C sort -z | xargs -0 -r sha256sum)
}

# expect_clean_error LABEL PATTERN ARGS...: granflow must exit with a code in
# 1..127, print nothing on stdout and exactly one line on stderr that
# matches the extended regex PATTERN (naming the key, value or file), show no
# crash, and leave $WORK exactly as it was (no file created or changed).
expect_clean_error() {
  local label=$1 pattern=$2
  shift 2
  local before after
  before=$(snapshot "$WORK")
  run_gf "$label" "$@"
  after=$(snapshot "$WORK")
  local ok=1
  CHECKS=$((CHECKS + 1))
  if [ "$RC" -eq 0 ]; then
    fail "$label: granflow $* exited 0, expected an error"; ok=0
  elif [ "$RC" -ge 128 ]; then
    fail "$label: granflow $* exited $RC (>= 128: killed by a signal / crash)"; ok=0
  fi
  local lines
  lines=$(grep -c . "$ERR")
  if [ "$lines" -ne 1 ]; then
    fail "$label: expected exactly one line on stderr, got $lines"; ok=0
  fi
  if [ -s "$OUT" ]; then
    fail "$label: expected nothing on stdout, got: $(head -c 200 "$OUT")"; ok=0
  fi
  if ! grep -Eq -- "$pattern" "$ERR"; then
    fail "$label: stderr does not match /$pattern/"; ok=0
  fi
  no_crash_in "$ERR" "$label" || ok=0
  if [ "$before" != "$after" ]; then
    fail "$label: the work directory changed:"
    diff <(echo "$before") <(echo "$after") | grep '^[<>] \./' | sed 's/^/  /'
    ok=0
    # Remove what the case created, so that later cases stay independent.
    comm -13 <(echo "$before" | awk '$2 == "f" { print $1 }' | LC_ALL=C sort) \
      <(echo "$after" | awk '$2 == "f" { print $1 }' | LC_ALL=C sort) |
      while read -r f; do (cd "$WORK" && rm -f -- "$f"); done
  fi
  if [ "$ok" -ne 1 ]; then
    echo "  command: granflow $*"
    echo "  exit code: $RC"
    sed 's/^/  stderr| /' "$ERR" | head -n 5
    return 1
  fi
  return 0
}

# wait_for_file FILE PID SECONDS: waits until FILE exists (returns 0), the
# process PID has ended (returns 1) or SECONDS have passed (returns 2).
wait_for_file() {
  local file=$1 pid=$2 limit=$3 t=0
  while [ "$t" -lt $((limit * 10)) ]; do
    [ -e "$file" ] && return 0
    kill -0 "$pid" 2>/dev/null || { [ -e "$file" ] && return 0; return 1; }
    sleep 0.1
    t=$((t + 1))
  done
  return 2
}

# interrupt_at_checkpoint LABEL CHECKPOINT ARGS...: runs granflow ARGS in the
# background, sends SIGINT once CHECKPOINT exists and checks the exit code
# 130 (a run that finished first is noted: the resume check that follows
# then compares a finished run).
interrupt_at_checkpoint() {
  local label=$1 checkpoint=$2
  shift 2
  "$GRANFLOW" "$@" >"$WORK/logs/$label.out" 2>"$WORK/logs/$label.err" &
  local pid=$!
  BG_PIDS="$pid"
  wait_for_file "$checkpoint" "$pid" 120
  kill -INT "$pid" 2>/dev/null
  wait "$pid"
  local rc=$?
  if [ "$rc" -eq 0 ]; then
    note "$label: the run finished before the signal; the resume check compares a finished run"
  else
    check "$label: SIGINT: exit code 130 (got $rc)" test "$rc" -eq 130
  fi
}
