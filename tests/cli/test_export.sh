#!/usr/bin/env bash
# `granflow export`: frames of a run file as extended XYZ (header with
# Lattice= and Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1, N particle
# lines equal to the run file's frame), negative indices from the end,
# refusal to replace a file without --overwrite, clean errors for bad frame
# indices and bad run files. Round trips: an exported XYZ, a granflow run
# file, a checkpoint and a LAMMPS data file as system.initial of a new run.
. "$(dirname "$0")/lib.sh" "$@"

SMALL_TOML=$DATA/cli/small_3d.toml
LAMMPS_STATE=$DATA/lammps/state_N256_phi0.66.data  # written by LAMMPS (tests/data/lammps/in.small_state.lmp)

nframes() { /usr/bin/python3 -c 'import h5py, sys; print(h5py.File(sys.argv[1])["/particles/all/position/value"].shape[0])' "$1"; }

mkdir src && cd src || exit 1
expect_ok run3d md -c "$SMALL_TOML" -o run.h5 --threads 2 || { echo "cannot make the run to export"; finish; }
expect_ok run2d md -c "$SMALL_TOML" --set system.dimension=2 --set system.volume_fraction=0.84 --set md.steps=60 \
  -o run2d.h5 --threads 2
cd "$WORK" || exit 1
frames=$(nframes src/run.h5)
check "the run stores several frames ($frames)" test "$frames" -ge 3

mkdir out && cd out || exit 1
# ---- frames of a 3D run -------------------------------------------------------
if expect_ok export-first export ../src/run.h5 --frame 0 -o f0.xyz; then
  check "export --frame 0 matches frame 0" $CHECK xyz f0.xyz ../src/run.h5 0
  check "export reports what it wrote" grep -q "wrote frame 0" "$OUT"
fi
if expect_ok export-last export ../src/run.h5 --frame -1 -o last.xyz; then
  check "export --frame -1 matches the last frame" $CHECK xyz last.xyz ../src/run.h5 -1
  check "export --frame -1 is frame $((frames - 1))" $CHECK xyz last.xyz ../src/run.h5 $((frames - 1))
  check "export: 3D header has pbc=\"T T T\"" grep -q 'pbc="T T T"' last.xyz
fi
if expect_ok export-default export ../src/run.h5 -o default.xyz; then
  check "export without --frame gives the last frame" cmp -s default.xyz last.xyz
fi
if expect_ok export-mid export ../src/run.h5 --frame 2 -o f2.xyz; then
  check "export --frame 2 matches frame 2" $CHECK xyz f2.xyz ../src/run.h5 2
  "$GRANFLOW" export ../src/run.h5 --frame -$((frames - 2)) -o f2b.xyz >/dev/null 2>&1
  check "export --frame -$((frames - 2)) is frame 2" test -f f2b.xyz
  check "  ... the same file" cmp -s f2.xyz f2b.xyz
  rm -f f2b.xyz
fi
check "export leaves no temporary file" test -z "$(find . -name '*.tmp')"

# ---- refusing, --overwrite, bad indices, bad run files ---------------------------
expect_clean_error export-exists 'last\.xyz' export ../src/run.h5 --frame 0 -o last.xyz
if expect_ok export-overwrite export ../src/run.h5 --frame 0 -o last.xyz --overwrite; then
  check "export --overwrite replaced the file with frame 0" cmp -s last.xyz f0.xyz
fi
expect_clean_error frame-too-big '999' export ../src/run.h5 --frame 999 -o bad.xyz
expect_clean_error frame-too-small '-999' export ../src/run.h5 --frame -999 -o bad.xyz
expect_clean_error frame-one-past "$frames" export ../src/run.h5 --frame "$frames" -o bad.xyz
expect_clean_error frame-not-int 'frame|abc' export ../src/run.h5 --frame abc -o bad.xyz
expect_clean_error export-missing 'nope\.h5' export nope.h5 -o bad.xyz
echo "not an HDF5 file" >text.h5
expect_clean_error export-text 'text\.h5' export text.h5 -o bad.xyz
$CHECK make-foreign foreign.h5
expect_clean_error export-foreign 'foreign\.h5' export foreign.h5 -o bad.xyz
expect_clean_error export-checkpoint 'run\.checkpoint\.h5' export ../src/run.checkpoint.h5 -o bad.xyz
expect_clean_error export-no-dir 'nodir' export ../src/run.h5 -o nodir/bad.xyz

# ---- 2D ---------------------------------------------------------------------------
if [ -f ../src/run2d.h5 ] && expect_ok export-2d export ../src/run2d.h5 -o last2d.xyz; then
  check "2D export matches the last frame (z = 0)" $CHECK xyz last2d.xyz ../src/run2d.h5 -1 --dim 2
  check "2D export: header has pbc=\"T T F\"" grep -q 'pbc="T T F"' last2d.xyz
fi
cd "$WORK" || exit 1

# ---- round trips: files as system.initial -------------------------------------------
mkdir again && cd again || exit 1
if [ -f ../out/f2.xyz ] && expect_ok from-xyz md -c "$SMALL_TOML" --set 'system.initial="../out/f2.xyz"' \
  --set md.steps=40 -o from_xyz.h5 --threads 2; then
  check "run from an exported xyz: layout" $CHECK layout from_xyz.h5 --particles 512 --last-step 40
  check "run from an exported xyz: starts from its state" $CHECK initial from_xyz.h5 ../out/f2.xyz xyz
fi
if [ -f ../out/last2d.xyz ] && expect_ok from-xyz-2d md -c "$SMALL_TOML" --set system.dimension=2 \
  --set 'system.initial="../out/last2d.xyz"' --set md.steps=40 -o from_xyz2d.h5 --threads 2; then
  check "2D run from an exported xyz: layout" $CHECK layout from_xyz2d.h5 --dim 2 --last-step 40
  check "2D run from an exported xyz: starts from its state" $CHECK initial from_xyz2d.h5 ../out/last2d.xyz xyz
fi
if expect_ok from-run md -c "$SMALL_TOML" --set 'system.initial="../src/run.h5"' --set md.steps=40 \
  -o from_run.h5 --threads 2; then
  check "run from a run file: layout" $CHECK layout from_run.h5 --particles 512 --last-step 40
  check "run from a run file: starts from its last frame" $CHECK initial from_run.h5 ../src/run.h5 run
fi
if expect_ok from-checkpoint md -c "$SMALL_TOML" --set 'system.initial="../src/run.checkpoint.h5"' --set md.steps=40 \
  -o from_ckpt.h5 --threads 2; then
  check "run from a checkpoint: layout" $CHECK layout from_ckpt.h5 --particles 512 --last-step 40
  check "run from a checkpoint: starts from its state" $CHECK initial from_ckpt.h5 ../src/run.checkpoint.h5 checkpoint
fi
if expect_ok from-lammps md --set "system.initial=\"$LAMMPS_STATE\"" --set md.steps=20 --set shear.rate=0.01 --set output.sample_every=5 \
    -o from_lammps.h5 --threads 2 --quiet; then
    check "run from a LAMMPS data file: layout (N = 256, 20 steps)" $CHECK layout from_lammps.h5 --particles 256 --last-step 20
    check "run from a LAMMPS data file: its N and box" $CHECK initial from_lammps.h5 "$LAMMPS_STATE" lammps
fi
cd "$WORK" || exit 1

finish
