#!/usr/bin/env bash
# Remakes the regression reference set tests/data/reference/ from the fixed
# runs of tests/regression/cases.py: only when a change of physics is
# intended (tests/data/README.md). Commit the new files with the change.
#
#   scripts/regenerate_reference.sh BUILD/granflow [GRANFLOW_OF_ANOTHER_KERNEL_PATH ...]
#
# Further binaries (built with -DGRANFLOW_NATIVE=OFF -DCMAKE_CXX_FLAGS=-march=x86-64-v3
# for AVX2, -march=x86-64 for scalar) must agree with the first within the
# checker's tolerances; their final-state hashes are stored too.
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD/granflow [GRANFLOW_OF_ANOTHER_KERNEL_PATH ...]" >&2
  exit 2
fi
ROOT=$(cd "$(dirname "$0")/.." && pwd)
main=$1
shift
also=()
if [ $# -gt 0 ]; then also=(--also "$@"); fi
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
exec /usr/bin/python3 "$ROOT/tests/regression/regenerate.py" "$main" "${also[@]}"
