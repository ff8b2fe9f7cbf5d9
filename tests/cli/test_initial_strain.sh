#!/usr/bin/env bash
# A run started from a file continues its strain (system.initial_strain =
# "continue", the default): the first frame's strain is the file's last, so
# strain and offset agree; "zero" starts the count from zero on purpose. A
# resumed run records the resume in its provenance.
. "$(dirname "$0")/lib.sh" "$@"

SMALL_TOML=$DATA/cli/small_3d.toml
expect_ok prep md -c "$SMALL_TOML" -o prep.h5 --threads 2 --quiet || finish

strain_of() {  # FILE FRAME
  /usr/bin/python3 -c 'import h5py, sys; print(repr(float(h5py.File(sys.argv[1])["/observables/strain/value"][int(sys.argv[2])])))' "$1" "$2"
}
last=$(strain_of prep.h5 -1)
check "the prepared run was sheared (strain $last)" /usr/bin/python3 -c "import sys; sys.exit(not float('$last') > 0.3)"

expect_ok continue md -c "$SMALL_TOML" --set "system.initial=\"prep.h5\"" --set shear.strain=0.1 -o cont.h5 --threads 2 --quiet
first=$(strain_of cont.h5 0)
check "continue: first frame strain $first equals the file's $last" test "$first" = "$last"
end=$(strain_of cont.h5 -1)
check "continue: the run adds its own strain 0.1 ($first -> $end)" \
  /usr/bin/python3 -c "import sys; sys.exit(not abs(float('$end') - float('$first') - 0.1) < 1e-3)"

expect_ok zero md -c "$SMALL_TOML" --set "system.initial=\"prep.h5\"" --set 'system.initial_strain="zero"' \
  --set shear.strain=0.1 -o zero.h5 --threads 2 --quiet
check "zero: first frame strain is 0 ($(strain_of zero.h5 0))" test "$(strain_of zero.h5 0)" = "0.0"
expect_clean_error bad-initial-strain 'system\.initial_strain' md -c "$SMALL_TOML" --set 'system.initial_strain="keep"' -o bad.h5

# A resume is recorded in the provenance.
expect_ok resume md -c "$SMALL_TOML" --set "system.initial=\"prep.h5\"" --set 'system.initial_strain="zero"' \
  --set shear.strain=0.1 -o zero.h5 --threads 1 --quiet --resume
check "resume recorded with its command line and thread count" /usr/bin/python3 -c '
import h5py, sys
r = h5py.File("zero.h5")["/granflow/provenance/resumes"].attrs
sys.exit(not ("--resume" in str(r["1_command_line"]) and str(r["1_threads"]) in ("1", "b\x271\x27")))'
finish
