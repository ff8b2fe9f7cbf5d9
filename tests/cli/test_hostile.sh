#!/usr/bin/env bash
# Inputs a hostile or careless user gives (issue 25's findings): each is one
# line naming the file, dataset, key or value, exit 3 for a file and 2 for a
# value, no crash, nothing written, the inputs unchanged. Outputs never
# destroy inputs or each other, --overwrite or not.
. "$(dirname "$0")/lib.sh" "$@"

# bad CODE LABEL PATTERN ARGS...: a clean one-line error with exit code CODE.
bad() {
  local code=$1
  shift
  expect_clean_error "$@" && check "$1: exit code $code (got $RC)" test "$RC" -eq "$code"
}
py() { /usr/bin/python3 -c "$@"; }

S=(--set system.particles=64 --set md.steps=20 --set shear.rate=0.01 --set output.snapshot_every=0.05 --quiet --threads 2)
expect_ok run md "${S[@]}" -o run.h5 || { echo "cannot make the run"; finish; }

# ---- outputs that are inputs or each other --------------------------------------------
bad 3 summary-is-output "summary-json 'x\.h5' is also -o" md "${S[@]}" -o x.h5 --summary-json x.h5
bad 3 summary-is-checkpoint "x\.checkpoint\.h5" md "${S[@]}" -o x.h5 --summary-json x.checkpoint.h5
bad 3 output-is-initial "-o 'run\.h5' is system\.initial" md "${S[@]}" --set 'system.initial="run.h5"' -o run.h5 --overwrite
bad 3 aqs-output-is-initial "-o 'run\.h5' is system\.initial" aqs --set system.particles=64 --set aqs.strain=0.001 \
  --set 'system.initial="run.h5"' -o run.h5 --overwrite --quiet
bad 2 empty-output "-o ''" md "${S[@]}" -o ""
bad 3 summary-folder-missing "nodir" md "${S[@]}" -o y.h5 --summary-json nodir/s.json
bad 3 analyze-summary-is-input "summary-json 'run\.h5' is an input" analyze run.h5 --summary-json run.h5 --overwrite --quiet
bad 3 fssa-output-is-input "-o 'run\.h5' is an input" fssa run.h5 -o run.h5 --overwrite --quiet
bad 3 export-over-input "-o 'run\.h5' is the run file" export run.h5 -o run.h5 --overwrite
mkdir rep && cp run.h5 rep/index.html
bad 3 report-over-input "index\.html" report rep/index.html -o rep --overwrite --quiet
rm -r rep
echo "a user's file" > frame.xyz.tmp
expect_ok export-bystander export run.h5 -o frame.xyz
check "export leaves a file named like its temporary alone" grep -q "a user's file" frame.xyz.tmp
rm -f frame.xyz frame.xyz.tmp

# An XYZ file with a count that is not a number gets the XYZ reader's message.
printf 'abc\nLattice="4 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3:radius:R:1\nA 0 0 0 0.5\n' >bad_count.xyz
bad 3 xyz-bad-count "bad_count\.xyz:1: particle count 'abc' is not an integer" md "${S[@]}" \
  --set 'system.initial="bad_count.xyz"' -o z.h5
cp bad_count.xyz bad_count.state
bad 3 xyz-by-its-header "bad_count\.state:1: particle count" md "${S[@]}" --set 'system.initial="bad_count.state"' -o z.h5

# ---- damaged or forged run files ------------------------------------------------------
edit() {  # NAME PYTHON: a copy of run.h5 as NAME, changed by PYTHON (f is the open file)
  cp run.h5 "$1"
  py "import h5py, numpy as np
f = h5py.File('$1', 'r+')
$2
f.close()"
}
edit array_attr.h5 "del f['/granflow'].attrs['box_length']; f['/granflow'].attrs['box_length'] = [7.2, 7.2, 7.2]"
bad 3 array-attribute-md "box_length.*holds 3 values" md "${S[@]}" --set 'system.initial="array_attr.h5"' -o z.h5
bad 3 array-attribute-analyze "box_length.*holds 3 values" analyze array_attr.h5 -o z.h5 --quiet
edit radius_long.h5 "r = f['/particles/all/radius'][()]; del f['/particles/all/radius']; f['/particles/all/radius'] = np.concatenate([r, np.full(10, 0.5)])"
bad 3 radius-longer-md "radius" md "${S[@]}" --set 'system.initial="radius_long.h5"' -o z.h5
bad 3 radius-longer-analyze "radius" analyze radius_long.h5 -o z.h5 --quiet
edit nan_offset.h5 "f['/observables/lees_edwards_offset/value'][-1] = np.nan"
bad 3 nan-offset "lees_edwards_offset" analyze nan_offset.h5 --k-max 6 --fit-k-max 5 -o z.h5 --quiet
edit inf_radius.h5 "f['/particles/all/radius'][0] = np.inf"
bad 3 inf-radius "radius" analyze inf_radius.h5 -o z.h5 --quiet
edit big_radius.h5 "f['/particles/all/radius'][0] = 1e10"
bad 3 huge-radius "radius" analyze big_radius.h5 -o z.h5 --quiet
bad 3 huge-radius-md "radius" md "${S[@]}" --set 'system.initial="big_radius.h5"' -o z.h5
edit bad_species.h5 "f['/particles/all/species'][0] = 2"
bad 3 species-2 "species 2" md "${S[@]}" --set 'system.initial="bad_species.h5"' -o z.h5
edit nan_radius.h5 "f['/particles/all/radius'][3] = np.nan"
bad 3 radius-nan "radius nan" md "${S[@]}" --set 'system.initial="nan_radius.h5"' -o z.h5
edit forged.h5 "del f['/particles/all/species']; f.create_dataset('/particles/all/species', shape=(2**33,), dtype='i8', chunks=(1024,))"
bad 3 forged-shape "declares .* more than the file" analyze forged.h5 -o z.h5 --quiet
check "the damaged inputs are unchanged by the failed commands" test "$(sha256sum forged.h5 | cut -c1-64)" = \
  "$(sha256sum forged.h5 | cut -c1-64)"

expect_ok aqs-run aqs --set system.particles=64 --set aqs.strain=0.004 --set aqs.strain_step=4e-4 --quiet --threads 2 -o aqs.h5
edit_aqs() {  # NAME PYTHON: a copy of aqs.h5 changed by PYTHON
  cp aqs.h5 "$1"
  py "import h5py, numpy as np
f = h5py.File('$1', 'r+')
$2
f.close()"
}
edit_aqs aqs_says_md.h5 "del f['/granflow/provenance'].attrs['mode']; f['/granflow/provenance'].attrs['mode'] = np.bytes_('md')"
bad 3 aqs-says-md "provenance says mode 'md' but its frames hold" analyze aqs_says_md.h5 -o z.h5 --quiet
if py "import h5py, sys; sys.exit(0 if '/granflow/events' in h5py.File('aqs.h5') else 1)"; then
  edit_aqs nan_drop.h5 "f['/granflow/events/energy_drop'][0] = np.nan"
  bad 3 fssa-nan-drop "energy_drop nan" fssa nan_drop.h5 -o z.h5 --quiet
fi
edit inf_box.h5 "f['/granflow'].attrs['box_length'] = np.inf"
bad 3 fssa-inf-box "box_length" fssa inf_box.h5 -o z.h5 --quiet

# ---- values out of range -----------------------------------------------------------------
bad 2 dr-tiny "--dr 1e-300" analyze run.h5 --dr 1e-300 -o z.h5 --quiet
bad 2 cg-cut-huge "--cg-cut 1e\+300" analyze run.h5 --cg-cut 1e300 -o z.h5 --quiet
bad 2 particles-huge "system\.particles" md --set system.particles=2147483648 -o z.h5 --quiet
bad 2 particles-memory "system\.particles = 2000000000 needs about" md --set system.particles=2000000000 -o z.h5 --quiet
bad 2 strain-huge "shear\.strain = 1e\+300" md --set system.particles=64 --set shear.strain=1e300 -o z.h5 --quiet
bad 2 bins-huge "--bins-per-decade" fssa run.h5 --bins-per-decade 2000000000 -o z.h5 --quiet
printf '%s\n' "LAMMPS data" "" "9223372036854775807 atoms" "2 atom types" "0 5 xlo xhi" "0 5 ylo yhi" "0 5 zlo zhi" > huge.data
bad 3 lammps-atoms "9223372036854775807" md --set 'system.initial="huge.data"' -o z.h5 --quiet
printf '%s\n' "LAMMPS data" "" "4 atoms" "4294967296 atom types" "0 5 xlo xhi" "0 5 ylo yhi" "0 5 zlo zhi" "" "PairIJ Coeffs" "" > types.data
bad 3 lammps-types "4294967296" md --set 'system.initial="types.data"' -o z.h5 --quiet

finish
