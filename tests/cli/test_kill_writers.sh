#!/usr/bin/env bash
# analyze, fssa and report killed with SIGKILL at moments drawn from a fixed
# seed, over their whole run: every kill leaves the output either absent or
# whole (the one atomic write of io/atomic_write.hpp; report publishes its
# staged folder only when every figure is drawn), and the inputs unchanged.
. "$(dirname "$0")/lib.sh" "$@"
PY=/usr/bin/python3
KILLS=${GRANFLOW_WRITER_KILLS:-6}
RANDOM=7

expect_ok run md -o run.h5 --set system.particles=512 --set md.steps=400 --set output.snapshot_every=0.0005 \
  --set packing.relax_kinetic_energy=1e-4 --threads 2 --quiet || { echo "cannot make the input"; finish; }
for L in 16 24; do
  $PY "$CLI_DIR/make_fssa_inputs.py" md "md_L$L.h5" --box $L --seed $L --events 3000
done
inputs_sum() { sha256sum run.h5 md_L16.h5 md_L24.h5 | sha256sum; }
before=$(inputs_sum)

whole_h5() {  # GROUP ATTRIBUTE FILE: the file opens and holds the attribute of the last group written
  $PY -c 'import h5py, sys; f = h5py.File(sys.argv[3], "r"); sys.exit(0 if sys.argv[2] in f[sys.argv[1]].attrs else 1)' "$@"
}
whole_page() { tail -c 20 "$1" | grep -q '</html>'; }

# kill_writer NAME SPAN OUTPUT CHECK... -- ARGS...: KILLS runs of granflow ARGS, each killed at a
# moment in [0, SPAN] s; CHECK... OUTPUT must hold for any output left.
kill_writer() {
  local name=$1 span=$2 output=$3 k
  shift 3
  local check=() ; while [ "$1" != "--" ]; do check+=("$1"); shift; done; shift
  for k in $(seq 1 "$KILLS"); do
    rm -rf "$output"
    local delay
    delay=$(awk -v r=$RANDOM -v s="$span" 'BEGIN { printf "%.3f", s * r / 32767 }')
    "$GRANFLOW" "$@" >"$WORK/logs/$name-$k.out" 2>"$WORK/logs/$name-$k.err" &
    local pid=$!
    sleep "$delay"
    kill -9 $pid 2>/dev/null
    wait $pid 2>/dev/null
    if [ -e "$output" ]; then
      check "$name kill $k (after ${delay} s): the output left is whole" "${check[@]}" "$output"
    else
      check "$name kill $k (after ${delay} s): no output" test ! -e "$output"
    fi
  done
}

span() {  # the wall time of one uninterrupted run of ARGS, in seconds
  local t0 t1
  t0=$(date +%s.%N)
  "$GRANFLOW" "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }'
}

ANA=(analyze run.h5 --threads 2 --quiet --fit-k-max 3 --xi-r-min 1.2 --overwrite)
t=$(span "${ANA[@]}" -o ana_ref.h5)
check "analyze: the uninterrupted run writes its output" whole_h5 /analysis/clusters mean_size ana_ref.h5
kill_writer analyze "$t" ana.h5 whole_h5 /analysis/clusters mean_size -- "${ANA[@]}" -o ana.h5

FSSA=(fssa md_L16.h5 md_L24.h5 --bootstrap 200 --quiet --overwrite)
t=$(span "${FSSA[@]}" -o fssa_ref.h5)
check "fssa: the uninterrupted run writes its output" whole_h5 /fssa/md fit_status fssa_ref.h5
kill_writer fssa "$t" fssa.h5 whole_h5 /fssa/md fit_status -- "${FSSA[@]}" -o fssa.h5

t=$(span report run.h5 ana_ref.h5 --quiet --overwrite -o rep_ref)
check "report: the uninterrupted run writes its page" whole_page rep_ref/index.html
whole_report() { whole_page "$1/index.html"; }
kill_writer report "$t" rep whole_report -- report run.h5 ana_ref.h5 --quiet --overwrite -o rep

check "the inputs are unchanged" test "$before" = "$(inputs_sum)"
finish
