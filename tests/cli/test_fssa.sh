#!/usr/bin/env bash
# `granflow fssa` end to end on small fake-but-valid run files (written by
# make_fssa_inputs.py with h5py): MD files laid out as the md writer lays
# them out, AQS files with /granflow/events, analyze outputs with the
# measured E(k) exponent. Checks the summary JSON (keys, intervals, the
# predicted d - 1 - d_f, the measured exponent, events per size, the common
# drop threshold, the seed's CCDF estimator, the threshold scan), the output
# file's layout and units, MD and AQS side by side, and the bad-input
# messages: one size only, no events, mixed dimensions, existing outputs,
# bad thresholds.
. "$(dirname "$0")/lib.sh" "$@"

MAKE="/usr/bin/python3 $CLI_DIR/make_fssa_inputs.py"
PY=/usr/bin/python3

mkdir in && cd in || exit 1
for L in 16 24 36; do
  for s in 1 2; do
    $MAKE md "md_L${L}_$s.h5" --box $L --seed $((L * 10 + s)) --events 1500
    $MAKE aqs "aqs_L${L}_$s.h5" --box $L --seed $((L * 10 + s + 5)) --events 1500
  done
done
$MAKE md md2d.h5 --box 16 --dim 2 --seed 3 --events 200
# Size ratio 2 (R_L = 1.0): d_m = 1.5, the unit of these runs' results.
for L in 16 24; do $MAKE md "md_ratio2_L$L.h5" --box $L --seed $((L * 10 + 1)) --events 1500 --large-radius 1.0; done
$MAKE analysis ana_ratio2.h5 --exponent 0.45 --stderr 0.05 --mode md --mean-diameter 1.5
$MAKE analysis ana_ratio14.h5 --exponent 0.45 --stderr 0.05 --mode md --mean-diameter 1.2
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
  KEYS='["d_f","d_f_ci_low","d_f_ci_high","tau","tau_ci_low","tau_ci_high","collapse_quality","events_per_size","predicted_spectrum_exponent","measured_spectrum_exponent","d_f_ccdf","d_f_ccdf_ci_low","d_f_ccdf_ci_high","predicted_spectrum_exponent_ci_low","predicted_spectrum_exponent_ci_high","predicted_spectrum_exponent_ccdf","predicted_spectrum_exponent_ccdf_ci_low","predicted_spectrum_exponent_ccdf_ci_high","drop_threshold","threshold_scan"]'
  check "md: every summary key" json_check md.json "all(k in j for k in $KEYS)"
  check "md: one route, no md_ keys" json_check md.json "j['routes'] == ['md'] and not any(k.startswith('md_') for k in j)"
  check "md: intervals hold the estimates" json_check md.json "j['tau_ci_low'] <= j['tau'] <= j['tau_ci_high'] and j['d_f_ci_low'] <= j['d_f'] <= j['d_f_ci_high']"
  # The fake files follow tau = 1.3, d_f = 1.5; the 95% intervals must hold them.
  check "md: tau interval covers the truth 1.3" json_check md.json "j['tau_ci_low'] <= 1.3 <= j['tau_ci_high'] and j['tau_ci_high'] - j['tau_ci_low'] < 0.3"
  check "md: d_f interval covers the truth 1.5" json_check md.json "j['d_f_ci_low'] <= 1.5 <= j['d_f_ci_high'] and j['d_f_ci_high'] - j['d_f_ci_low'] < 1.5"
  check "md: predicted = d - 1 - d_f" json_check md.json "abs(j['predicted_spectrum_exponent'] - (3 - 1 - j['d_f'])) < 1e-12"
  check "md: predicted interval from d_f's" json_check md.json "abs(j['predicted_spectrum_exponent_ci_low'] - (2 - j['d_f_ci_high'])) < 1e-12 and abs(j['predicted_spectrum_exponent_ci_high'] - (2 - j['d_f_ci_low'])) < 1e-12"
  check "md: the seed's estimator with its interval" json_check md.json "j['d_f_ccdf_ci_low'] <= j['d_f_ccdf'] <= j['d_f_ccdf_ci_high'] and abs(j['predicted_spectrum_exponent_ccdf'] - (2 - j['d_f_ccdf'])) < 1e-12 and abs(j['predicted_spectrum_exponent_ccdf_ci_low'] - (2 - j['d_f_ccdf_ci_high'])) < 1e-12"
  # The ramp steps (0.01 code units) are the median |dU|: the default cut is 4 of them, in k_s d_m^2.
  check "md: drop threshold 4 x the largest median" json_check md.json "abs(j['drop_threshold'] - 0.04 / 1.44) < 1e-9 and j['drop_threshold_multiple'] == 4"
  check "md: threshold scan at 0.5 ... 8 medians" json_check md.json \
    "[p['multiple'] for p in j['threshold_scan']] == [0.5, 1, 2, 4, 8] and all(abs(p['threshold'] - p['multiple'] * 0.01 / 1.44) < 1e-9 for p in j['threshold_scan']) and all(set(p) >= {'threshold', 'd_f', 'tau', 'd_f_ccdf', 'collapse_quality'} for p in j['threshold_scan'])"
  check "md: the scan at the default cut is the fit" json_check md.json "[(p['d_f'], p['tau']) for p in j['threshold_scan'] if p['multiple'] == 4] == [(j['d_f'], j['tau'])]"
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
assert r.attrs["fit_status"] in ("ok", b"ok")  # fixed-length strings read as bytes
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
assert len(f["fssa/md/bootstrap/d_f_ccdf"]) == 30
scan = f["fssa/md/threshold_scan"]
assert list(scan["multiple"][()]) == [0.5, 1, 2, 4, 8]
for d in ["threshold", "events", "tau", "d_f", "collapse_quality", "d_f_ccdf", "d_f_ccdf_own"]:
    assert len(scan[d]) == 5, d
assert np.allclose(f["fssa/md/runs/noise"][()], 0.01 / 1.44), "steady median |dU| in k_s d_m^2"
assert np.allclose(f["fssa/md/runs/drop_threshold"][()], 0.04 / 1.44), "one common cut"
assert np.allclose(f["fssa/md/runs/own_threshold"][()], 0.08 / 1.44), "8 x each run's own median"
assert np.isfinite(r.attrs["d_f_ccdf"]) and abs(r.attrs["drop_threshold"] - 0.04 / 1.44) < 1e-9
PYEOF
fi

# An absolute --threshold (code units) overrides the multiple: drops of 1-2 go.
if expect_ok md-threshold fssa $IN/md_L*.h5 -o md_thr.h5 --summary-json md_thr.json --bootstrap 5 --threshold 2 --quiet; then
  check "threshold: the given cut, in k_s d_m^2" json_check md_thr.json "abs(j['drop_threshold'] - 2 / 1.44) < 1e-12 and j['drop_threshold_multiple'] is None"
  check "threshold: fewer events" json_check md_thr.json \
    "sum(s['events'] for s in j['events_per_size']) < sum(s['events'] for s in json.load(open('md.json'))['events_per_size'])"
fi
# Merging is an option; its scan is shown beside the unmerged one. The rises
# here are two ramp steps (2 medians): below 1 median nothing is joined (the
# joining itself: tests/avalanche/test_md_events.cpp); below 3 every drop
# joins the one before, into one event per run that starts before strain 1.
if expect_ok md-merge fssa $IN/md_L*.h5 -o md_merge.h5 --summary-json md_merge.json --bootstrap 5 --merge-rise 1 --scan 1,4 --quiet; then
  check "merge: scan merged and unmerged" json_check md_merge.json \
    "[(p['multiple'], p['merge_rise']) for p in j['threshold_scan']] == [(1, 1), (4, 1), (1, 0), (4, 0)] and j['merge_rise'] == 1"
  check "merge: rises above the merge level join nothing" json_check md_merge.json \
    "j['threshold_scan'][0]['events'] == j['threshold_scan'][2]['events'] and j['d_f'] == json.load(open('md.json'))['d_f']"
fi
expect_clean_error merge-all 'no md events in the steady state' fssa $IN/md_L*.h5 -o x.h5 --merge-rise 3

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
# ---- units from each run's radii (issue 23, section 6) ---------------------------------
if expect_ok ratio2 fssa $IN/md_ratio2_L*.h5 -o ratio2.h5 --summary-json ratio2.json --bootstrap 5 --analysis $IN/ana_ratio2.h5 --quiet; then
  check "ratio 2: d_m = 1.5 recorded" json_check ratio2.json "j['mean_diameter'] == 1.5"
  check "ratio 2: sizes in d_m (16 / 1.5)" json_check ratio2.json "abs(j['events_per_size'][0]['box_length'] - 16 / 1.5) < 1e-9"
  check "ratio 2: threshold in k_s d_m^2 (0.04 / 2.25)" json_check ratio2.json "abs(j['drop_threshold'] - 0.04 / 2.25) < 1e-9"
  check "ratio 2: the file's d_m" $PY -c "import h5py,sys; f=h5py.File('ratio2.h5'); sys.exit(0 if f['fssa'].attrs['mean_diameter'] == 1.5 and f['fssa/md'].attrs['mean_diameter'] == 1.5 else 1)"
fi
expect_clean_error mixed-ratio 'mixed particle sizes.*md_L16_1\.h5.*1\.2.*md_ratio2_L16\.h5.*1\.5' fssa $IN/md_L16_1.h5 $IN/md_ratio2_L16.h5 -o x.h5
expect_clean_error mixed-ratio-analysis 'mixed particle sizes.*ana_ratio14\.h5' fssa $IN/md_ratio2_L*.h5 -o x.h5 --analysis $IN/ana_ratio14.h5
expect_clean_error exists 'md\.h5.*exists' fssa $IN/md_L16_1.h5 -o md.h5
expect_clean_error json-exists 'md\.json.*exists' fssa $IN/md_L16_1.h5 -o new.h5 --summary-json md.json
expect_clean_error missing 'nope\.h5' fssa nope.h5 -o x.h5
expect_clean_error not-a-run 'ana_md\.h5' fssa $IN/ana_md.h5 -o x.h5
expect_clean_error analysis-not-analysis 'md_L16_1\.h5.*analysis/spectrum' fssa $IN/md_L16_1.h5 -o x.h5 --analysis $IN/md_L16_1.h5
expect_clean_error bad-bootstrap 'bootstrap' fssa $IN/md_L16_1.h5 -o x.h5 --bootstrap 0
expect_clean_error negative-threshold '--threshold -1 must be' fssa $IN/md_L16_1.h5 -o x.h5 --threshold -1
expect_clean_error nan-threshold '--threshold nan must be' fssa $IN/md_L16_1.h5 -o x.h5 --threshold nan
expect_clean_error nan-multiple '--threshold-multiple nan must be' fssa $IN/md_L16_1.h5 -o x.h5 --threshold-multiple nan
expect_clean_error negative-relative '--relative-threshold -2 must be' fssa $IN/md_L16_1.h5 -o x.h5 --relative-threshold -2
expect_clean_error negative-merge '--merge-rise -1 must be' fssa $IN/md_L16_1.h5 -o x.h5 --merge-rise -1
expect_clean_error zero-scan '--scan 0 must be' fssa $IN/md_L16_1.h5 -o x.h5 --scan 1,0
expect_clean_error zero-blocks '--bootstrap-blocks' fssa $IN/md_L16_1.h5 -o x.h5 --bootstrap-blocks 0
if expect_ok overwrite fssa $IN/md_L16_1.h5 $IN/md_L24_1.h5 -o md.h5 --bootstrap 5 --overwrite --quiet; then
  check "overwrite: replaced" $PY -c "import h5py,sys; f=h5py.File('md.h5'); sys.exit(0 if f['fssa/md'].attrs['runs'] == 2 else 1)"
fi
check "no temporary files left" test -z "$(find . -name '*.tmp')"

finish
