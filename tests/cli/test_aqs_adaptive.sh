#!/usr/bin/env bash
# The adaptive strain step (aqs.max_strain_step) keeps the statistics: from
# one seeded jammed start (2D, N = 128), over the same strain window,
#  - a fixed run at the adaptive run's finest step (strain_step / 2^k <=
#    min_strain_step, refine off: every step one unit, the most precise
#    event search there is) and
#  - the adaptive run (strain_step 2e-4, bisected down to 6.25e-6, grown up
#    to 1.6e-3)
# find the same events at the same strains, with energy and stress drops
# equal within 1e-6 relative (the minimiser's tolerance: the runs reach the
# same minima by different paths), while the adaptive run needs far fewer
# minimisations (printed, and at most 1 / 1.5 of the fixed run's: this
# start's first ~1e-3 of strain has sigma < 0, where U falls at every unit
# step, so every unit there is an "event" of the energy test and the
# adaptive step cannot grow; 1.9x fewer over strain 0.03). The
# fixed refined run (strain_step 2e-4, today's default refinement) is run
# too, and its cost printed beside. Also: the adaptive run resumed after a
# SIGINT ends bit for bit as the uninterrupted one; the key's bad values.
. "$(dirname "$0")/lib.sh" "$@"
AQS="/usr/bin/python3 $CLI_DIR/check_aqs.py"
S=(--set system.particles=128 --set system.dimension=2 --set system.volume_fraction=0.86 --set aqs.strain=0.01
  --set aqs.snapshot_every=25 --quiet --threads 2)
UNIT=6.25e-6
ADAPT=(--set aqs.strain_step=2e-4 --set aqs.refine=true --set aqs.min_strain_step=$UNIT --set aqs.max_strain_step=1.6e-3)

expect_ok fixed aqs "${S[@]}" --set aqs.strain_step=$UNIT --set aqs.snapshot_every=400 -o fixed.h5 --summary-json fixed.json
expect_ok refined aqs "${S[@]}" --set aqs.strain_step=2e-4 --set aqs.refine=true --set aqs.min_strain_step=$UNIT \
  -o refined.h5 --summary-json refined.json
expect_ok adaptive aqs "${S[@]}" "${ADAPT[@]}" -o adaptive.h5 --summary-json adaptive.json
check "adaptive: aqs layout" $AQS layout adaptive.h5 2
check "adaptive == fixed at the finest step: same events, same drops" $AQS matched fixed.h5 adaptive.h5 $UNIT 1e-6
check "minimisations: adaptive <= fixed / 1.5" /usr/bin/python3 - <<'PY'
import json, sys
c = {n: json.load(open(n + ".json")) for n in ("fixed", "refined", "adaptive")}
for n, j in c.items():
    print(f"{n}: {j['events']} events, {j['minimisations']} minimisations "
          f"({j['minimisations_per_unit_strain']:.4g} per unit strain, "
          f"{j['force_evaluations_per_unit_strain']:.4g} force evaluations per unit strain, {j['wall_seconds']:.1f} s)")
sys.exit(not (c["adaptive"]["minimisations"] * 1.5 <= c["fixed"]["minimisations"] and
              c["adaptive"]["aqs_steps"] == c["refined"]["aqs_steps"] == 50))
PY

# Resume: interrupt by SIGINT after the first checkpoint, resume, compare.
LONG=("${S[@]}" "${ADAPT[@]}" --set aqs.strain=0.015 --set output.checkpoint_every=0.2)
expect_ok long-ref aqs "${LONG[@]}" -o ref.h5
"$GRANFLOW" aqs "${LONG[@]}" -o cut.h5 >"$WORK/logs/cut.out" 2>"$WORK/logs/cut.err" &
pid=$!
BG_PIDS="$pid"
wait_for_file cut.checkpoint.h5 "$pid" 120
kill -INT "$pid" 2>/dev/null
wait "$pid"
rc=$?
if [ "$rc" -eq 0 ]; then
  note "the run finished before the signal; the resume check compares a finished run"
else
  check "SIGINT: exit code 130 (got $rc)" test "$rc" -eq 130
fi
expect_ok resume aqs "${LONG[@]}" -o cut.h5 --resume
check "adaptive: resumed run equals the uninterrupted one bit for bit" $AQS same ref.h5 cut.h5

bad() { expect_clean_error "$@"; }
O=(-o bad.h5 --set system.particles=64 --set aqs.strain=0.001 --quiet)
bad max-below-step 'aqs\.max_strain_step' aqs "${O[@]}" --set aqs.refine=true --set aqs.max_strain_step=5e-5
bad max-without-refine 'aqs\.refine' aqs "${O[@]}" --set aqs.max_strain_step=1e-3
bad max-negative 'aqs\.max_strain_step' aqs "${O[@]}" --set aqs.max_strain_step=-1
finish
