#!/usr/bin/env bash
# One md or aqs run of a study, restartable:
#   run_granflow.sh GRANFLOW MODE RUN.h5 SUMMARY.json THREADS [--set key=value ...]
# The run is finished when SUMMARY.json exists (Snakemake then skips it). An
# unfinished run with a checkpoint (RUN.checkpoint.h5, written every
# output.checkpoint_every seconds and on SIGINT/SIGTERM) is resumed with
# --resume; without one it starts again (--overwrite replaces a partial file).
set -euo pipefail
if [ $# -lt 5 ]; then
  echo "usage: $0 GRANFLOW MODE RUN.h5 SUMMARY.json THREADS [granflow args ...]" >&2
  exit 2
fi
granflow=$1 mode=$2 run=$3 summary=$4 threads=$5
shift 5
case "$mode" in md | aqs) ;; *) echo "run_granflow.sh: mode '$mode' is not md or aqs" >&2; exit 2 ;; esac
checkpoint="${run%.h5}.checkpoint.h5"
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
mkdir -p "$(dirname "$run")"
if [ -e "$checkpoint" ] && [ -e "$run" ]; then
  echo "run_granflow.sh: resuming '$run' from '$checkpoint'"
  exec "$granflow" "$mode" -o "$run" --summary-json "$summary" --threads "$threads" --quiet --resume "$@"
fi
exec "$granflow" "$mode" -o "$run" --summary-json "$summary" --threads "$threads" --quiet --overwrite "$@"
