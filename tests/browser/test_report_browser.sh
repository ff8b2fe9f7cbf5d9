#!/usr/bin/env bash
# The report of the smallest inputs with every figure and the answer table
# (tests/cli/report_inputs.sh) opened in headless Chromium by check_page.py:
# every image loads, no console error, the answer table is shown with data,
# no sideways scroll at laptop sizes, figures scaled, and it prints. The
# full-page screenshot, the printed PDF and the report itself are kept in
# ARTEFACT_DIR. A copy of the page with a figure removed and a console
# error injected must fail the same check, naming both.
#   bash test_report_browser.sh PATH_TO_GRANFLOW TESTS_DATA_DIR ARTEFACT_DIR
ARTEFACTS=${3:?usage: bash $0 PATH_TO_GRANFLOW TESTS_DATA_DIR ARTEFACT_DIR}
mkdir -p "$ARTEFACTS" && ARTEFACTS=$(cd "$ARTEFACTS" && pwd)
. "$(dirname "$0")/../cli/lib.sh" "$@"
. "$CLI_DIR/report_inputs.sh"
BROWSER_DIR=$(cd "$CLI_DIR/../browser" && pwd)

t0=$(date +%s)
if ! make_report_inputs in; then
  echo "cannot make the inputs of the report"
  finish
fi
note "inputs: $(($(date +%s) - t0)) s"
FIGS=pdf_du,pdf_omega,correlation,xi_s_phi,spectrum,ccdf_raw,ccdf_collapsed,clusters,xi_c_phi,psi,flow_rate,flow_phi
FIGS=$FIGS,md_aqs_stress,md_aqs_spectrum,md_aqs_ccdf,threshold_scan
if expect_ok report report "${REPORT_INPUTS[@]}" -o rep; then
  check "the report has all 16 figures" /usr/bin/python3 "$CLI_DIR/check_report.py" rep --figures $FIGS
  # No artefact of an earlier run may stand in for this one's.
  rm -rf "$ARTEFACTS/report" "$ARTEFACTS"/report_* && cp -r rep "$ARTEFACTS/report"
  t1=$(date +%s)
  check "the report in Chromium" /usr/bin/python3 "$BROWSER_DIR/check_page.py" rep/index.html --table answer \
    --viewport 1366x768 --viewport 1024x768 --artefacts "$ARTEFACTS" --name report
  note "browser: $(($(date +%s) - t1)) s; screenshot $ARTEFACTS/report_screenshot.png"
  check "a full-page screenshot (1366 px wide, longer than the screen) and a PDF were kept" /usr/bin/python3 - \
    "$ARTEFACTS" <<'PYEOF'
import struct, sys
png = open(sys.argv[1] + "/report_screenshot.png", "rb").read(24)
w, h = struct.unpack(">II", png[16:24])
assert png[:8] == b"\x89PNG\r\n\x1a\n" and w == 1366 and h > 768 * 4, (w, h)
assert open(sys.argv[1] + "/report_print.pdf", "rb").read(5) == b"%PDF-"
PYEOF
  # The same page with a figure gone and a script error must fail, each named.
  cp -r rep broken && rm broken/spectrum.png
  sed -i 's|</body>|<script>console.error("injected error")</script></body>|' broken/index.html
  /usr/bin/python3 "$BROWSER_DIR/check_page.py" broken/index.html --table answer >broken.out 2>&1
  rc=$?
  check "a broken report fails the check (exit $rc)" test "$rc" -eq 1
  check "  naming the missing figure" grep -q "image 'spectrum.png' did not load" broken.out
  check "  and the console error" grep -q 'console error: .*injected error' broken.out
  sed 's/^/  broken page| /' broken.out
fi
finish
