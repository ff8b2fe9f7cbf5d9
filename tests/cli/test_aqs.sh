#!/usr/bin/env bash
# granflow aqs end to end, 2D and 3D: the run-file layout (displacement
# frames, per-step and event tables, event energies and stress drops equal to
# the per-step differences), identical results for 1 and 2 threads, a
# SIGINT-interrupted run resumed to the same bits, event refinement inside
# the coarse step, the summary keys, export of a frame, and every bad input
# of the issue.
. "$(dirname "$0")/lib.sh" "$@"
AQS="/usr/bin/python3 $CLI_DIR/check_aqs.py"
SMALL_AQS=(--set system.particles=128 --set aqs.strain=0.02 --set aqs.strain_step=2e-4 --set aqs.snapshot_every=20 --quiet)

for d in 3 2; do
  phi=$([ "$d" = 3 ] && echo 0.66 || echo 0.86)
  S=("${SMALL_AQS[@]}" --set system.dimension=$d --set system.volume_fraction=$phi)
  expect_ok "aqs$d" aqs "${S[@]}" -o run$d.h5 --threads 2 --summary-json run$d.json
  check "$d D: aqs layout" $AQS layout run$d.h5 $d
  check "$d D: summary keys" /usr/bin/python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
keys = ["aqs_steps", "events", "mean_iterations_per_step", "mean_force_evaluations_per_step", "seconds_per_step",
        "mean_shear_stress", "mean_energy_drop"]
sys.exit(any(k not in j for k in keys) or j["aqs_steps"] != 100 or j["events"] < 1)' run$d.json
  expect_ok "aqs$d-1thread" aqs "${S[@]}" -o one$d.h5 --threads 1
  check "$d D: 1 and 2 threads give the same bits" $AQS same run$d.h5 one$d.h5
  # The last frame as extended XYZ, the displacement in place of the velocity.
  if expect_ok "aqs$d-export" export run$d.h5 -o last$d.xyz; then
    check "$d D: exported aqs frame matches the run file" $CHECK xyz last$d.xyz run$d.h5 -1 --dim $d
  fi
done

# Refinement: the first refined event lies inside the coarse run's first event step.
S=("${SMALL_AQS[@]}" --set system.dimension=2 --set system.volume_fraction=0.86)
expect_ok refine aqs "${S[@]}" --set aqs.refine=true --set aqs.min_strain_step=1e-5 -o refined.h5 --threads 2
check "refined events within min_strain_step and inside the coarse step" $AQS bracket run2.h5 refined.h5 1e-5
check "each event's release is its net drop plus the affine step's work" $AQS release refined.h5
check "after a refined event the sub-step grows back" $AQS regrowth refined.h5 2e-4 1e-5

# Resume: interrupt by SIGINT after the first checkpoint, resume, compare.
LONG=("${SMALL_AQS[@]}" --set aqs.strain=0.06 --set output.checkpoint_every=0.2)
expect_ok long-ref aqs "${LONG[@]}" -o ref.h5 --threads 2
interrupt_at_checkpoint cut cut.checkpoint.h5 aqs "${LONG[@]}" -o cut.h5 --threads 2
expect_ok resume aqs "${LONG[@]}" -o cut.h5 --threads 2 --resume
check "resumed run equals the uninterrupted one bit for bit" $AQS same ref.h5 cut.h5

# A signal during the initial minimisation of a random start (over 10 s at
# N = 16384 here; 4096 took 0.9 s, less than the test's 1.5 s): exit 130
# soon after, nothing written.
stopped_before_output initial 'initial minimisation; nothing was written' \
  aqs --set system.particles=16384 --set aqs.strain=0.01 -o run.h5 --threads 2

# Bad input: one line naming the key, nothing written.
bad() { expect_clean_error "$@"; }
O=(-o bad.h5 --set system.particles=128 --quiet)
bad step-zero 'aqs\.strain_step' aqs "${O[@]}" --set aqs.strain_step=0
bad step-nan 'aqs\.strain_step' aqs "${O[@]}" --set aqs.strain_step=nan
bad step-big 'aqs\.strain_step' aqs "${O[@]}" --set aqs.strain_step=0.02
bad tolerance-unreachable 'minimise\.force_tolerance.*precision' aqs "${O[@]}" --set minimise.force_tolerance=1e-20
bad minimiser 'aqs\.minimiser' aqs "${O[@]}" --set 'aqs.minimiser="newton"'
bad refine-steps 'aqs\.min_strain_step' aqs "${O[@]}" --set aqs.refine=true --set aqs.min_strain_step=1e-3
bad refine-type 'aqs\.refine' aqs "${O[@]}" --set aqs.refine=1
# The minimiser keys both drivers share moved to [minimise]: the old names say so.
bad old-tolerance-key 'aqs\.force_tolerance is now minimise\.force_tolerance' aqs "${O[@]}" --set aqs.force_tolerance=1e-9
printf '[aqs]\nmax_iterations = 10\n' >old_keys.toml
bad old-budget-key 'old_keys\.toml:2: aqs\.max_iterations is now minimise\.max_iterations' aqs "${O[@]}" -c old_keys.toml
bad output-exists 'run3\.h5' aqs --set system.particles=128 --quiet -o run3.h5

# A minimisation over its budget: exit 5, names the step, the residual and the key; the state is checkpointed.
run_gf budget aqs "${SMALL_AQS[@]}" --set minimise.max_iterations=3 -o budget.h5 --threads 2
check "budget: exit code 5 (got $RC)" test "$RC" -eq 5
check "budget: the message names the residual and minimise.max_iterations" grep -q "max|F_i|.*minimise.max_iterations" "$ERR"
no_crash_in "$ERR" budget

# A run file written before [minimise] stored aqs.force_tolerance and
# aqs.max_iterations in its config: --resume reads them under the new names
# (a note says so) instead of refusing the run.
OLD=(--set system.particles=128 --set aqs.strain=1e-3 --set aqs.strain_step=2e-4 --threads 2 -o oldnames.h5)
expect_ok oldnames-run aqs "${OLD[@]}" --quiet
/usr/bin/python3 - oldnames.checkpoint.h5 <<'PY'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    g = f["/granflow/checkpoint"]
    out, moved, section = [], [], None
    for line in g["config"][()].decode().split("\n"):
        section = line if line.startswith("[") else section
        if section == "[minimise]":
            moved += [line] if line.startswith(("force_tolerance", "max_iterations")) else []
            continue
        out.append(line)
        if line == "[aqs]":
            out += moved
    del g["config"]
    g.create_dataset("config", data=np.bytes_("\n".join(out)))
PY
check "oldnames: the checkpoint's config names aqs.force_tolerance" \
  /usr/bin/python3 -c 'import h5py,sys; t=h5py.File("oldnames.checkpoint.h5")["/granflow/checkpoint/config"][()].decode(); sys.exit("[minimise]" in t or "\nforce_tolerance" not in t)'
expect_ok oldnames-resume aqs "${OLD[@]}" --resume
check "oldnames: the resume notes the renamed keys" grep -q "aqs.force_tolerance -> minimise.force_tolerance" "$ERR"
finish
