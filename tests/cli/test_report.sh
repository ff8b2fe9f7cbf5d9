#!/usr/bin/env bash
# `granflow report` on tiny inputs made here with the built binary: md runs
# at two volume fractions and two rates (N = 256, one at N = 512), an aqs
# run, their analyze outputs and an fssa output of both routes. Checks that
# index.html references every figure, every figure is a drawn PNG, the
# figures these inputs allow are drawn and the others are listed as not
# available with the reason; the table of fitted numbers names units and
# files; a second report refuses to replace index.html without --overwrite.
# Bad inputs give one-line errors and create nothing: a missing file, a
# non-HDF5 file, HDF5 of no known kind (a checkpoint), mixed dimensions, a
# python without matplotlib, a missing script; an aqs run without events
# still gives a page that says so.
. "$(dirname "$0")/lib.sh" "$@"
. "$CLI_DIR/report_inputs.sh"

PY=/usr/bin/python3
CHECK_REPORT="$PY $CLI_DIR/check_report.py"

ok=1
make_report_inputs in || ok=0
cd in || exit 1
expect_ok aqs0 aqs -o aqs_quiet.h5 --set aqs.strain=2e-4 --set aqs.strain_step=1e-4 "${REPORT_AQS[@]}" || ok=0
expect_ok md2d md -o md_2d.h5 --set system.dimension=2 --set system.volume_fraction=0.84 --set system.particles=256 \
  --set shear.rate=1e-3 "${REPORT_MD[@]}" || ok=0
expect_ok md-ratio2 md -o md_256_ratio2.h5 --set system.particles=256 --set system.size_ratio=2 --set shear.rate=1e-3 "${REPORT_MD[@]}" || ok=0
if [ "$ok" -ne 1 ]; then
  echo "cannot make the inputs of the report"
  finish
fi
events=$($PY -c 'import h5py, sys; f = h5py.File(sys.argv[1]); print(len(f["granflow/events/energy_drop"]) if "granflow/events/energy_drop" in f else 0)' aqs_quiet.h5)
check "the quiet aqs run has no events ($events)" test "$events" -eq 0
cd "$WORK" || exit 1
IN=in
ALL=("${REPORT_INPUTS[@]}")

# ---- the full report -------------------------------------------------------------------
FIGS=pdf_du,pdf_omega,correlation,xi_s_phi,spectrum,ccdf_raw,ccdf_collapsed,clusters,xi_c_phi,psi,flow_rate,flow_phi
FIGS=$FIGS,md_aqs_stress,md_aqs_spectrum,md_aqs_ccdf,threshold_scan
if expect_ok full report "${ALL[@]}" -o rep; then
  no_crash_in "$ERR" full
  check "full: stdout says what it wrote" grep -q "wrote 'rep/index.html': 16 figures, 0 not available" "$OUT"
  check "full: all 16 figures are drawn PNGs referenced by the page" $CHECK_REPORT rep --figures $FIGS \
    --text 'xi_S from C_pair' --text 'beta, E(k) ~ k^beta' --text 'tau (md)' --text 'd_f (aqs)' \
    --text 'steady shear stress' --text 'k_s/d_m' --text '<td>d_m</td>' --text "$IN/fssa.h5" --text "$IN/ana_062.h5"
  check "full: no finished run is called unfinished" bash -c "! grep -q 'is unfinished' rep/index.html"
  check "full: axis labels name units (PNG text is not searchable; the page names them)" grep -q 'd_m = 1.2' rep/index.html
  # The steady-state stress in the table is the md series mean over strain > 0.5, times d_m = 1.2 (k_s/d_m).
  check "full: steady stress converted to k_s/d_m" $PY - rep/index.html $IN/md_256_066.h5 <<'PYEOF'
import re, sys, h5py, numpy as np
page = open(sys.argv[1]).read()
f = h5py.File(sys.argv[2])
s, g = f["granflow/series/shear_stress"][()], f["granflow/series/strain"][()]
want = s[g > 0.5].mean() * 1.2
row = re.search(r"steady shear stress \(md N=256 phi=0.660, rate 0.001\)</td><td class=\"num\">([^<]+)</td>", page)
assert row, "no steady-stress row for md_256_066"
assert abs(float(row.group(1)) - want) <= 1e-3 * abs(want), (row.group(1), want)
PYEOF
fi
expect_clean_error exists 'rep/index.html.*exists.*--overwrite' report "${ALL[@]}" -o rep
if expect_ok overwrite report "${ALL[@]}" -o rep --overwrite --quiet; then
  check "overwrite: quiet prints nothing" test ! -s "$OUT"
  check "overwrite: the report is whole again" $CHECK_REPORT rep --figures $FIGS
fi

# ---- units from the inputs' radii (issue 23, section 6): size ratio 2, d_m = 0.5 + 1.0 ----------
if expect_ok ratio2 report $IN/md_256_ratio2.h5 -o ratio2 --quiet; then
  check "ratio 2: the page's unit is d_m = 1.5" grep -q 'd_m = 1.5 (2 R_S)' ratio2/index.html
  check "ratio 2: steady stress converted with d_m = 1.5" $PY - ratio2/index.html $IN/md_256_ratio2.h5 <<'PYEOF'
import re, sys, h5py
page = open(sys.argv[1]).read()
f = h5py.File(sys.argv[2])
s, g = f["granflow/series/shear_stress"][()], f["granflow/series/strain"][()]
want = s[g > 0.5].mean() * 1.5
row = re.search(r"steady shear stress \(md N=256[^)]*\)</td><td class=\"num\">([^<]+)</td>", page)
assert row, "no steady-stress row"
assert abs(float(row.group(1)) - want) <= 1e-3 * abs(want), (row.group(1), want)
PYEOF
fi
expect_clean_error mixed-ratio "mixed particle sizes.*md_256_066.h5.*1.2.*md_256_ratio2.h5.*1.5" report $IN/md_256_066.h5 $IN/md_256_ratio2.h5 -o bad

# ---- a figure that fails leaves nothing: the page stays as it was -------------------------
cp $IN/ana_066.h5 ana_broken.h5
$PY -c "import h5py, sys; f = h5py.File('ana_broken.h5', 'a'); del f['analysis/correlation/r']"
expect_fail_clean() {  # NAME REGEX ARGS...: exit 1, the regex on stderr, one line per failure
  local name=$1 regex=$2
  shift 2
  "$GRANFLOW" "$@" >"$name.out" 2>"$name.err"
  local code=$?
  check "$name: exit 1 (was $code)" test "$code" -eq 1
  check "$name: names the figure and its input" grep -Eq "$regex" "$name.err"
}
expect_fail_clean broken-new 'figure failed: correlation from .*ana_broken\.h5' report ana_broken.h5 -o broken
check "broken: no output folder" test ! -e broken
check "broken: no staging folder left" test -z "$(find . -maxdepth 1 -name '.*staging*')"
before=$(sha256sum rep/index.html)
expect_fail_clean broken-over 'figure failed: correlation' report ana_broken.h5 -o rep --overwrite
check "broken: the existing report is untouched" test "$before" = "$(sha256sum rep/index.html)"

# ---- partial inputs: what cannot be drawn says why ----------------------------------------
if expect_ok partial report $IN/md_256_066.h5 $IN/aqs_quiet.h5 -o partial; then
  check "partial: only the run figures; the rest are not available with reasons" $CHECK_REPORT partial \
    --figures md_aqs_stress --missing pdf_du,correlation,spectrum,ccdf_raw,ccdf_collapsed,threshold_scan,clusters,psi,flow_rate,flow_phi \
    --text "aqs_quiet.h5&#x27; (aqs) has no events" --text 'needs a granflow fssa output'
fi
if expect_ok one-phi report $IN/ana_066.h5 -o onephi; then
  check "one phi: xi_S against phi says it needs two volume fractions" $CHECK_REPORT onephi \
    --figures correlation,spectrum,clusters,psi --missing xi_s_phi,xi_c_phi --text 'two or more volume fractions'
fi

# ---- bad inputs ---------------------------------------------------------------------
echo "not hdf5" >notes.txt
expect_clean_error missing "nope.h5.*no such file" report nope.h5 -o bad
expect_clean_error not-hdf5 "notes.txt.*not an HDF5 file" report notes.txt -o bad
expect_clean_error checkpoint "md_256_066.checkpoint.h5.*no known kind" report $IN/md_256_066.checkpoint.h5 -o bad
expect_clean_error mixed-dims "mixed dimensions.*2D.*md_2d.h5.*3D" report $IN/md_256_066.h5 $IN/md_2d.h5 -o bad
expect_clean_error no-output "output|-o" report $IN/md_256_066.h5
# A python without its site packages has no matplotlib, numpy or h5py.
printf '#!/bin/sh\nexec /usr/bin/python3 -S "$@"\n' >nosite.sh && chmod +x nosite.sh
GRANFLOW_PYTHON=$WORK/nosite.sh expect_clean_error no-matplotlib "install python3-matplotlib python3-h5py" \
  report $IN/md_256_066.h5 -o bad
GRANFLOW_PYTHON=/nonexistent/python3 expect_clean_error no-python "python '/nonexistent/python3'.*GRANFLOW_PYTHON" \
  report $IN/md_256_066.h5 -o bad
GRANFLOW_REPORT_SCRIPT=/nonexistent/report.py expect_clean_error no-script "report script '/nonexistent/report.py'" \
  report $IN/md_256_066.h5 -o bad

finish
