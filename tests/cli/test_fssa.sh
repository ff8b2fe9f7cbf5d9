#!/usr/bin/env bash
# `granflow fssa` end to end on small fake-but-valid run files (written by
# make_fssa_inputs.py with h5py): MD files laid out as the md writer lays
# them out, AQS files with /granflow/events, analyze outputs with the
# measured E(k) exponent. Checks the summary JSON (keys, intervals, the
# predicted d - 1 - d_f, the measured exponent, events per size), the output
# file's layout and units, MD and AQS side by side, and the bad-input
# messages: one size only, no events, mixed dimensions, existing outputs.
. "$(dirname "$0")/lib.sh" "$@"

MAKE="/usr/bin/python3 $CLI_DIR/make_fssa_inputs.py"
PY=/usr/bin/python3

mkdir in && cd in || exit 1
for L in 16 24 36; do
  for s in 1 2; do
    $MAKE md "md_L${L}_$s.h5" --box $L --seed $((L * 10 + s)) --events 800
    $MAKE aqs "aqs_L${L}_$s.h5" --box $L --seed $((L * 10 + s + 5)) --events 800
  done
done
$MAKE md md2d.h5 --box 16 --dim 2 --seed 3 --events 200
$MAKE aqs aqs_empty.h5 --box 16 --seed 9 --events 0
$MAKE analysis ana_md.h5 --exponent 0.45 --stderr 0.05 --mode md
$MAKE analysis ana_md2.h5 --exponent 0.55 --stderr 0.05 --mode md
$MAKE analysis ana_aqs.h5 --exponent 0.30 --stderr 0.10 --mode aqs
cd "$WORK" || exit 1
IN=in

# json_check FILE PYTHON_EXPR: the expression (with j = the summary) must be true.
json_check() {
  $PY - "$1" "$2" <<'PYEOF'
import json, math, sys
j = json.load(open(sys.argv[1]))
ok = eval(sys.argv[2])
if not ok:
    print("  json check failed: " + sys.argv[2])
sys.exit(0 if ok else 1)
PYEOF
}

expected_events() { $MAKE truth "$1"; }

# ---- MD only: three sizes, the fit and the summary ----------------------------------
if expect_ok md-only fssa $IN/md_L*.h5 -o md.h5 --summary-json md.json --bootstrap 30 --analysis $IN/ana_md.h5 $IN/ana_md2.h5; then
  no_crash_in "$ERR" md-only
  check "md: table names the fit" grep -q 'tau = ' "$OUT"
  check "md: table columns name units" grep -q 'L \[d_m\]' "$OUT"
  KEYS='["d_f","d_f_ci_low","d_f_ci_high","tau","tau_ci_low","tau_ci_high","collapse_quality","events_per_size","predicted_spectrum_exponent","measured_spectrum_exponent"]'
  check "md: every summary key" json_check md.json "all(k in j for k in $KEYS)"
  check "md: one route, no md_ keys" json_check md.json "j['routes'] == ['md'] and not any(k.startswith('md_') for k in j)"
  check "md: intervals hold the estimates" json_check md.json "j['tau_ci_low'] <= j['tau'] <= j['tau_ci_high'] and j['d_f_ci_low'] <= j['d_f'] <= j['d_f_ci_high']"
  # The fake files follow tau = 1.3, d_f = 1.5; the 95% intervals must hold them.
  check "md: tau interval covers the truth 1.3" json_check md.json "j['tau_ci_low'] <= 1.3 <= j['tau_ci_high'] and j['tau_ci_high'] - j['tau_ci_low'] < 0.3"
  check "md: d_f interval covers the truth 1.5" json_check md.json "j['d_f_ci_low'] <= 1.5 <= j['d_f_ci_high'] and j['d_f_ci_high'] - j['d_f_ci_low'] < 1.5"
  check "md: predicted = d - 1 - d_f" json_check md.json "abs(j['predicted_spectrum_exponent'] - (3 - 1 - j['d_f'])) < 1e-12"
  check "md: measured = inverse-variance mean 0.5" json_check md.json "abs(j['measured_spectrum_exponent'] - 0.5) < 1e-12"
  check "md: collapse quality finite and positive" json_check md.json "0 < j['collapse_quality'] < 5"
  n16=$(( $(expected_events $IN/md_L16_1.h5) + $(expected_events $IN/md_L16_2.h5) ))
  check "md: events at L = 16 are the $n16 drops past strain 1" json_check md.json \
    "[s['events'] for s in j['events_per_size']][0] == $n16 and [s['runs'] for s in j['events_per_size']] == [2, 2, 2]"
  check "md: sizes in d_m (16 / 1.2)" json_check md.json "abs(j['events_per_size'][0]['box_length'] - 16 / 1.2) < 1e-9"
  check "md: output layout and units" $PY - md.h5 <<'PYEOF'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
r = f["fssa/md"]
need = ["tau", "tau_ci_low", "tau_ci_high", "d_f", "d_f_ci_low", "d_f_ci_high", "collapse_quality",
        "predicted_spectrum_exponent", "measured_spectrum_exponent", "fit_status"]
missing = [a for a in need if a not in r.attrs]
assert not missing, missing
assert r.attrs["fit_status"] == "ok"
for k in range(3):
    g = r["L_%d" % k]
    for d in ["catalogue/energy_drop", "ccdf_energy_drop/probability", "ccdf_stress_drop/stress_drop",
              "density_energy_drop/density", "collapsed/x", "collapsed/ccdf_scaled", "collapsed/density_scaled",
              "collapsed_seed/x"]:
        assert d in g, (k, d)
    p = g["ccdf_energy_drop/probability"][()]
    assert p[0] == 1.0 and np.all(np.diff(p) < 0), "CCDF starts at 1 and falls"
    e = g["ccdf_energy_drop/energy_drop"][()]
    assert np.allclose(np.sort(g["catalogue/energy_drop"][()] / 1.44)[0], e[0]), "CCDF in k_s d_m^2"
    L = g.attrs["box_length"]
    assert np.allclose(g["collapsed_seed/x"][()], e / L ** 1.5), "seed collapse at d_f = 1.5"
    d_f = r.attrs["d_f"]
    assert np.allclose(g["collapsed/x"][()], e / L ** d_f), "collapse at the fitted d_f"
def units(name, obj):
    if isinstance(obj, h5py.Dataset) and "unit" not in obj.attrs:
        raise SystemExit("no unit on " + name)
f.visititems(units)
assert "command_line" in f["fssa/provenance"].attrs
assert len(f["fssa/inputs"].attrs["run_files"]) == 6
assert len(f["fssa/md/bootstrap/tau"]) == 30
PYEOF
fi

# Same seed, same numbers: the bootstrap is reproducible.
if expect_ok md-again fssa $IN/md_L*.h5 -o md_again.h5 --summary-json md_again.json --bootstrap 30 --analysis $IN/ana_md.h5 $IN/ana_md2.h5 --quiet; then
  check "md: a second run gives the same summary" json_check md_again.json \
    "j == json.load(open('md.json'))"
fi

# ---- MD and AQS side by side ----------------------------------------------------------
if expect_ok both fssa $IN/md_L*.h5 $IN/aqs_L*.h5 -o both.h5 --summary-json both.json --bootstrap 20 \
  --analysis $IN/ana_md.h5 $IN/ana_aqs.h5 --quiet; then
  for p in md aqs; do
    check "both: ${p}_ keys" json_check both.json "all(('${p}_' + k) in j for k in $KEYS)"
  done
  check "both: top level is the md route" json_check both.json "j['route'] == 'md' and j['d_f'] == j['md_d_f']"
  check "both: measured per route" json_check both.json "j['md_measured_spectrum_exponent'] == 0.45 and j['aqs_measured_spectrum_exponent'] == 0.3"
  check "both: aqs tau interval covers 1.3" json_check both.json "j['aqs_tau_ci_low'] <= 1.3 <= j['aqs_tau_ci_high']"
  check "both: groups for both routes" $PY -c "import h5py,sys; f=h5py.File('both.h5'); sys.exit(0 if 'md' in f['fssa'] and 'aqs' in f['fssa'] else 1)"
fi

# ---- bad input ----------------------------------------------------------------------------
# One size: no fit, said so; the CCDFs are still written.
if expect_ok one-size fssa $IN/md_L16_1.h5 $IN/md_L16_2.h5 -o one.h5 --summary-json one.json --bootstrap 5; then
  check "one size: the note says why" grep -q 'only one system size' "$ERR"
  check "one size: d_f is null" json_check one.json "j['d_f'] is None and j['tau_ci_low'] is None and 'one system size' in j['fit_status']"
  check "one size: CCDFs written" $PY -c "import h5py,sys; f=h5py.File('one.h5'); sys.exit(0 if len(f['fssa/md/L_0/ccdf_energy_drop/probability']) > 100 else 1)"
fi
# A run without events: named in a note, the others still analysed.
if expect_ok one-empty fssa $IN/aqs_L16_1.h5 $IN/aqs_empty.h5 $IN/aqs_L24_1.h5 -o empty.h5 --bootstrap 5 --quiet; then
  check "empty run: the note names it" grep -q "aqs_empty.h5' has no aqs events" "$ERR"
fi
expect_clean_error all-empty 'no aqs events.*aqs_empty\.h5' fssa $IN/aqs_empty.h5 -o x.h5
expect_clean_error mixed-dims 'mixed dimensions.*md_L16_1\.h5.*md2d\.h5' fssa $IN/md_L16_1.h5 $IN/md2d.h5 -o x.h5
expect_clean_error exists 'md\.h5.*exists' fssa $IN/md_L16_1.h5 -o md.h5
expect_clean_error json-exists 'md\.json.*exists' fssa $IN/md_L16_1.h5 -o new.h5 --summary-json md.json
expect_clean_error missing 'nope\.h5' fssa nope.h5 -o x.h5
expect_clean_error not-a-run 'ana_md\.h5' fssa $IN/ana_md.h5 -o x.h5
expect_clean_error analysis-not-analysis 'md_L16_1\.h5.*analysis/spectrum' fssa $IN/md_L16_1.h5 -o x.h5 --analysis $IN/md_L16_1.h5
expect_clean_error bad-bootstrap 'bootstrap' fssa $IN/md_L16_1.h5 -o x.h5 --bootstrap 0
if expect_ok overwrite fssa $IN/md_L16_1.h5 $IN/md_L24_1.h5 -o md.h5 --bootstrap 5 --overwrite --quiet; then
  check "overwrite: replaced" $PY -c "import h5py,sys; f=h5py.File('md.h5'); sys.exit(0 if f['fssa/md'].attrs['runs'] == 2 else 1)"
fi
check "no temporary files left" test -z "$(find . -name '*.tmp')"

finish
