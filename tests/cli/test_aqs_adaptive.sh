#!/usr/bin/env bash
# The adaptive strain step (aqs.max_strain_step) keeps the fixed refined
# run's statistics, in steady state: from one seeded 2D N = 128 packing
# pre-sheared to strain 0.1 (unrefined steps of 1e-3),
#  - the fixed refined run (strain_step 2e-4, events bisected to 6.25e-6:
#    the studies' scheme) and
#  - the adaptive run (the same, with moves of up to 8 strain steps)
# over strain 0.06 find the same events, at the same strains, with energy
# and stress drops equal within 1e-6 relative (the minimiser's tolerance:
# the runs reach the same minima by different paths), while the adaptive
# run needs fewer minimisations and force evaluations (printed; it needs at
# most 0.85 of the fixed run's minimisations, 0.72 measured). Also: the
# adaptive run resumed after a SIGINT ends bit for bit as the uninterrupted
# one; the key's bad values.
. "$(dirname "$0")/lib.sh" "$@"
AQS="/usr/bin/python3 $CLI_DIR/check_aqs.py"
S=(--set system.particles=128 --set system.dimension=2 --set system.volume_fraction=0.86 --quiet --threads 2)
expect_ok preshear aqs "${S[@]}" --set aqs.strain=0.1 --set aqs.strain_step=1e-3 --set aqs.snapshot_every=0 -o pre.h5
R=(--set 'system.initial="pre.h5"' --set aqs.strain=0.06 --set aqs.snapshot_every=50 --set aqs.strain_step=2e-4
  --set aqs.refine=true --set aqs.min_strain_step=6.25e-6 --quiet)
ADAPT=(--set aqs.max_strain_step=1.6e-3)

expect_ok refined aqs "${R[@]}" --threads 2 -o refined.h5 --summary-json refined.json
expect_ok adaptive aqs "${R[@]}" "${ADAPT[@]}" --threads 2 -o adaptive.h5 --summary-json adaptive.json
check "adaptive: aqs layout" $AQS layout adaptive.h5 2
check "adaptive == fixed refined: same events, same drops" $AQS matched refined.h5 adaptive.h5 6.25e-6 1e-6
check "cost: adaptive minimisations <= 0.85 of the fixed refined run's, fewer force evaluations" /usr/bin/python3 - <<'PY'
import json, sys
c = {n: json.load(open(n + ".json")) for n in ("refined", "adaptive")}
for n, j in c.items():
    print(f"{n}: {j['events']} events, {j['minimisations']} minimisations "
          f"({j['minimisations_per_unit_strain']:.4g} per unit strain, "
          f"{j['force_evaluations_per_unit_strain']:.4g} force evaluations per unit strain, {j['wall_seconds']:.1f} s)")
r, a = c["refined"], c["adaptive"]
sys.exit(not (a["minimisations"] <= 0.85 * r["minimisations"] and
              a["force_evaluations_per_unit_strain"] < r["force_evaluations_per_unit_strain"] and
              a["aqs_steps"] == r["aqs_steps"] == 300))
PY

# Resume: interrupt by SIGINT after the first checkpoint, resume, compare.
L0=("${R[@]}" "${ADAPT[@]}" --set aqs.strain=0.02 --set output.checkpoint_every=0.2)
LONG=("${L0[@]}" --threads 2)
expect_ok long-ref aqs "${LONG[@]}" -o ref.h5
interrupt_at_checkpoint cut cut.checkpoint.h5 aqs "${LONG[@]}" -o cut.h5
expect_ok resume aqs "${LONG[@]}" -o cut.h5 --resume
check "adaptive: resumed run equals the uninterrupted one bit for bit" $AQS same ref.h5 cut.h5
expect_ok one-thread aqs "${L0[@]}" --threads 1 -o one.h5
check "adaptive: one thread equals two bit for bit" $AQS same ref.h5 one.h5

bad() { expect_clean_error "$@"; }
O=(-o bad.h5 --set system.particles=64 --set aqs.strain=0.001 --quiet)
bad max-below-step 'aqs\.max_strain_step' aqs "${O[@]}" --set aqs.refine=true --set aqs.max_strain_step=5e-5
bad max-without-refine 'aqs\.refine' aqs "${O[@]}" --set aqs.refine=false --set aqs.max_strain_step=1e-3
bad max-negative 'aqs\.max_strain_step' aqs "${O[@]}" --set aqs.max_strain_step=-1
finish
