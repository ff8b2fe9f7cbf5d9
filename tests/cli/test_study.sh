#!/usr/bin/env bash
# The study workflow end to end: studies/small.yaml through snakemake
# (md and aqs -> analyze -> fssa -> report) writes results/small/report/
# index.html with every figure drawn; a second snakemake has nothing to do
# (finished runs are skipped); an interrupted run (SIGTERM: exit 130, its
# checkpoint kept, no summary) is resumed from its checkpoint; a study file
# with an unknown key or a bad value stops snakemake with a message naming it.
. "$(dirname "$0")/lib.sh" "$@"

ROOT=$(cd "$CLI_DIR/../.." && pwd)
SNAKEFILE=$ROOT/workflow/Snakefile
export USER=${USER:-$(id -un)}   # snakemake needs it
export PATH=$(dirname "$GRANFLOW"):$PATH
if ! command -v snakemake >/dev/null; then
  fail "snakemake is not installed (apt-get install snakemake; scripts/setup.sh installs it)"
  finish
fi
sm() { snakemake -s "$SNAKEFILE" "$@"; }

# ---- the small study ---------------------------------------------------------------
mkdir small && cd small || exit 1
t0=$(date +%s)
sm --configfile "$ROOT/studies/small.yaml" --cores 2 >snakemake.log 2>&1
rc=$?
took=$(($(date +%s) - t0))
note "small study: ${took} s on 2 cores"
CHECKS=$((CHECKS + 1))
if [ "$rc" -ne 0 ]; then
  fail "snakemake on studies/small.yaml exited $rc"
  grep -A12 'Error in rule' snakemake.log | head -30
  for f in results/small/logs/*.log; do echo "--- $f"; tail -3 "$f"; done | head -40
else
  FIGS=pdf_du,pdf_omega,correlation,xi_s_phi,spectrum,ccdf_raw,ccdf_collapsed,clusters,xi_c_phi,psi,flow_rate,flow_phi
  FIGS=$FIGS,md_aqs_stress,md_aqs_spectrum,md_aqs_ccdf
  check "small: the report has every figure" /usr/bin/python3 "$CLI_DIR/check_report.py" results/small/report \
    --figures $FIGS --text 'tau (md)' --text 'results/small/fssa/phi0.66.fssa.h5'
  n_runs=$(ls results/small/runs/*.json | wc -l)
  check "small: 24 runs finished (2 phi x 2 N x 2 seeds x (2 md rates + aqs)), got $n_runs" test "$n_runs" -eq 24
  check "small: one fssa output per phi" test -s results/small/fssa/phi0.62.fssa.h5 -a -s results/small/fssa/phi0.66.fssa.h5
  check "small: fssa left out the eventless aqs route below jamming, with a note" \
    grep -q 'aqs: no events in any run; the route is left out' results/small/logs/phi0.62.fssa.log
  sm --configfile "$ROOT/studies/small.yaml" --cores 2 >again.log 2>&1
  check "small: a second snakemake has nothing to do" grep -q 'Nothing to be done' again.log
fi
cd "$WORK" || exit 1

# ---- resume an interrupted run ---------------------------------------------------------
mkdir resume && cd resume || exit 1
cat >resume.yaml <<'YAML'
name: resume
dimension: 3
volume_fractions: [0.66]
sizes: [512]
seeds: [1]
routes: [md]
rates: [1.0e-5]
strain: 1.0  # long enough (~4 s) that the SIGTERM below lands before the run ends
steady_strain: 0.1
set: {packing.relax_kinetic_energy: 1.0e-4}
md_set: {output.snapshot_every: 0.1}
analyze_args: ["--fit-k-max", "3"]
fssa_args: ["--bootstrap", "10"]
YAML
RUN=results/resume/runs/md_phi0.66_N512_rate1e-05_s1
# The job's own command, from snakemake's dry run, started by hand and interrupted.
cmd=$(sm --configfile resume.yaml -n -p --cores 1 "$RUN.json" 2>/dev/null | grep 'run_granflow.sh' | sed 's/ > .*//')
CHECKS=$((CHECKS + 1))
if [ -z "$cmd" ]; then
  fail "resume: no run_granflow.sh command in snakemake's dry run"
else
  mkdir -p results/resume/runs
  eval "exec $cmd" >first.log 2>&1 &   # exec: $! is granflow itself (run_granflow.sh execs it)
  pid=$!
  BG_PIDS="$pid"
  wait_for_file "$RUN.h5" "$pid" 60
  sleep 1
  kill -TERM "$pid" 2>/dev/null
  wait "$pid"
  rc=$?
  check "resume: the interrupted run exits 130 ($rc)" test "$rc" -eq 130
  check "resume: a checkpoint and no summary" test -s "$RUN.checkpoint.h5" -a ! -e "$RUN.json"
  sm --configfile resume.yaml --cores 2 >snakemake.log 2>&1
  check "resume: snakemake finishes the study ($?)" test -s results/resume/report/index.html
  check "resume: the run was resumed" grep -q "resuming '$RUN.h5'" results/resume/logs/md_phi0.66_N512_rate1e-05_s1.log
  check "resume: the run file records the resume (/granflow/provenance/resumes)" /usr/bin/python3 -c \
    'import h5py, sys; f = h5py.File(sys.argv[1]); sys.exit(0 if "granflow/provenance/resumes" in f else 1)' "$RUN.h5"
fi
cd "$WORK" || exit 1

# ---- bad study files -------------------------------------------------------------------
bad_study() {  # LABEL PATTERN YAML
  printf '%s\n' "$3" >"$1.yaml"
  sm --configfile "$1.yaml" --cores 1 -n >"$1.log" 2>&1
  local rc=$?
  CHECKS=$((CHECKS + 1))
  if [ "$rc" -eq 0 ]; then fail "$1: snakemake accepted the study"; return; fi
  grep -Eq "$2" "$1.log" || { fail "$1: no message matching /$2/"; sed 's/^/  | /' "$1.log" | head -8; }
  [ ! -e results ] || fail "$1: results/ was created"
}
GOOD='dimension: 3
volume_fractions: [0.66]
sizes: [256]
seeds: [1]
routes: [md]
rates: [1.0e-3]
strain: 0.5
steady_strain: 0.1'
bad_study unknown-key "granflow study: unknown study key\(s\) 'volume_fraction'" \
  "$(echo "$GOOD" | sed 's/volume_fractions/volume_fraction/')"
bad_study bad-route "study key 'routes' must be a list of md and/or aqs" "$(echo "$GOOD" | sed 's/\[md\]/[md, lammps]/')"
bad_study bad-dim "study key 'dimension' must be 2 or 3" "$(echo "$GOOD" | sed 's/dimension: 3/dimension: 4/')"
bad_study no-steady "study key 'strain' \(0.05\) must exceed steady_strain" "$(echo "$GOOD" | sed 's/strain: 0.5/strain: 0.05/')"
bad_study no-binary "granflow binary '/nonexistent/granflow' not found" "$GOOD
granflow: /nonexistent/granflow"
bad_study aqs-no-steady "study key 'aqs_strain' \(0.1\) must exceed aqs_steady_strain" "$(echo "$GOOD" | sed 's/\[md\]/[md, aqs]/')
aqs_strain: 0.1
aqs_steady_strain: 0.2"

# Per-route sizes and steady states: aqs runs only at aqs_sizes, each route's
# runs carry its own output.steady_strain, analyze starts there.
check "aqs_sizes and aqs_steady_strain expand into the runs and analyses" /usr/bin/python3 - "$CLI_DIR/../../workflow" "$GRANFLOW" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import study
s = study.load({"dimension": 3, "volume_fractions": [0.66], "sizes": [256, 512], "aqs_sizes": [256], "seeds": [1],
                "routes": ["md", "aqs"], "rates": [1e-3], "strain": 0.5, "steady_strain": 0.3, "aqs_strain": 0.2,
                "aqs_steady_strain": 0.1, "granflow": sys.argv[2]}, [])
runs = study.runs(s)
aqs = sorted(r["N"] for r in runs.values() if r["mode"] == "aqs")
md = sorted(r["N"] for r in runs.values() if r["mode"] == "md")
assert aqs == [256] and md == [256, 512], (aqs, md)
for r in runs.values():
    want = "output.steady_strain=0.1" if r["mode"] == "aqs" else "output.steady_strain=0.3"
    assert want in r["sets"], r["sets"]
assert s["analyze_args"]["aqs"][:2] == ["--from-strain", "0.1"] and s["analyze_args"]["md"][:2] == ["--from-strain", "0.3"]
assert "--steady-strain" not in s["fssa_args"]
PY

finish
