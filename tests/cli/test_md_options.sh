#!/usr/bin/env bash
# `granflow md` options: --print-config (every key documented, and its output
# read back with -c gives the same output), -c FILE, --set overrides and
# their precedence, and small runs in the main variants: 3D from a config
# file, 2D at phi = 0.84, shear.scheme = "affine-remap", and an unsheared run
# (shear.rate = 0 with md.steps). Every run file is checked with h5py.
. "$(dirname "$0")/lib.sh" "$@"

SMALL_TOML=$DATA/cli/small_3d.toml
KEYS="system.dimension system.particles system.volume_fraction system.size_ratio system.seed
system.initial contact.stiffness contact.restitution shear.rate shear.strain shear.scheme md.dt
md.skin md.steps packing.relax_kinetic_energy packing.relax_max_steps output.sample_every
output.snapshot_every output.checkpoint_every output.steady_strain"

# ---- --print-config -------------------------------------------------------
mkdir pc && cd pc || exit 1
expect_ok print-config md --print-config && {
  cp "$OUT" printed.toml
  check "--print-config writes nothing on stderr" test ! -s "$ERR"
  check "--print-config creates no file" test "$(ls)" = printed.toml
  # every key = value line has a comment line right above it
  check "--print-config: every key has a comment line above it" awk '
    /^[ \t]*$/ { prev = ""; next }
    /^#/ { prev = "#"; next }
    /^\[/ { prev = ""; next }
    { if (prev != "#") { print "  no comment above: " $0; bad = 1 } prev = "" }
    END { exit bad }' printed.toml
  section=""
  missing=""
  for key in $KEYS; do
    s=${key%%.*}
    leaf=${key#*.}
    awk -v s="[$s]" -v leaf="$leaf" '
      /^\[/ { in_s = ($0 == s) }
      in_s && $1 == leaf && $2 == "=" { found = 1 }
      END { exit !found }' printed.toml || missing="$missing $key"
  done
  check "--print-config lists every key (missing:${missing:- none})" test -z "$missing"
  check "--print-config shows the defaults (N = 4096, phi = 0.66, 3D)" \
    grep -qx 'particles = 4096' printed.toml
  grep -qx 'volume_fraction = 0.66' printed.toml || fail "--print-config: volume_fraction default is not 0.66"
  # fed back with -c, the same output
  expect_ok print-config-again md -c printed.toml --print-config &&
    check "--print-config output read back with -c prints the same" cmp -s printed.toml "$OUT"
}

# --print-config with -c and --set: the resolved config; --set beats the file.
cat >partial.toml <<'EOF'
[shear]
rate = 0.002
scheme = "affine-remap"
[system]
dimension = 2
EOF
expect_ok print-resolved md -c partial.toml --set shear.rate=0.003 --set 'system.initial="some state.xyz"' \
  --set md.steps=77 --print-config && {
  cp "$OUT" resolved.toml
  check "--set overrides the file (rate = 0.003)" grep -qx 'rate = 0.003' resolved.toml
  check "-c file value kept (scheme = \"affine-remap\")" grep -qx 'scheme = "affine-remap"' resolved.toml
  check "-c file value kept (dimension = 2)" grep -qx 'dimension = 2' resolved.toml
  check "--set string value (initial = \"some state.xyz\")" grep -qx 'initial = "some state.xyz"' resolved.toml
  check "--set integer value (steps = 77)" grep -qx 'steps = 77' resolved.toml
  expect_ok print-resolved-again md -c resolved.toml --print-config &&
    check "resolved --print-config read back with -c prints the same" cmp -s resolved.toml "$OUT"
}
cd "$WORK" || exit 1

# stripped of comments, a --print-config output is what the run file stores
strip_config() { grep -v '^#' "$1" | grep -v '^[[:space:]]*$'; }

# ---- 3D run from a config file, with an override ---------------------------
mkdir run3d && cd run3d || exit 1
if expect_ok run3d md -c "$SMALL_TOML" --set output.sample_every=3 -o r3.h5 --summary-json r3.json --threads 2; then
  check "3D run: summary on stdout" grep -q 'granflow md: 3D, N = 512, phi = 0.66' "$OUT"
  check "3D run: steady-state means printed" grep -q 'shear stress sigma' "$OUT"
  steps=$(/usr/bin/python3 -c 'import json; print(json.load(open("r3.json"))["steps"])')
  check "3D run: summary JSON" $CHECK summary r3.json --steady
  check "3D run: run file layout" $CHECK layout r3.h5 --dim 3 --particles 512 --last-step "$steps"
  check "3D run: several frames stored (snapshot_every = 0.1)" /usr/bin/python3 -c '
import h5py, sys; sys.exit(0 if h5py.File("r3.h5")["/particles/all/position/value"].shape[0] >= 3 else 1)'
  check "3D run: stored config has the file's and the --set values" \
    $CHECK config r3.h5 system.particles 512 shear.rate 0.01 output.sample_every 3 output.snapshot_every 0.1
  check "3D run: series sampled every 3 steps (--set output.sample_every=3)" \
    $CHECK series-steps r3.h5 3 $((steps / 3 * 3)) 3
  check "3D run: strain 0.4 reached" /usr/bin/python3 -c '
import h5py, sys; s = h5py.File("r3.h5")["/observables/strain/value"][-1]; sys.exit(0 if 0.4 <= s < 0.41 else 1)'
  "$GRANFLOW" md -c "$SMALL_TOML" --set output.sample_every=3 --print-config >printed.toml 2>/dev/null
  /usr/bin/python3 -c 'import h5py; print(h5py.File("r3.h5")["/granflow/provenance/config"][()].decode(), end="")' >stored.toml
  check "3D run: the stored config is the resolved --print-config (without comments)" \
    diff <(strip_config printed.toml) <(strip_config stored.toml)
  check "3D run: checkpoint at the end, no temporary file" test -f r3.checkpoint.h5 -a -z "$(find . -name '*.tmp')"
fi
cd "$WORK" || exit 1

# ---- 2D run, phi = 0.84 ---------------------------------------------------
mkdir run2d && cd run2d || exit 1
if expect_ok run2d md -c "$SMALL_TOML" --set system.dimension=2 --set system.volume_fraction=0.84 \
  --set md.steps=150 -o r2.h5 --summary-json r2.json --threads 2; then
  check "2D run: summary says 2D, phi = 0.84" grep -q 'granflow md: 2D, N = 512, phi = 0.84' "$OUT"
  check "2D run: run file layout (2D, last step 150)" $CHECK layout r2.h5 --dim 2 --particles 512 --last-step 150
  check "2D run: summary JSON" $CHECK summary r2.json --steady
  check "2D run: JSON says dimension 2 and 150 steps" /usr/bin/python3 -c '
import json, sys; j = json.load(open("r2.json")); sys.exit(0 if j["dimension"] == 2 and j["steps"] == 150 else 1)'
fi
cd "$WORK" || exit 1

# ---- affine-remap -----------------------------------------------------------
mkdir affine && cd affine || exit 1
if expect_ok affine md -c "$SMALL_TOML" --set 'shear.scheme="affine-remap"' --set md.steps=150 \
  -o ar.h5 --summary-json ar.json --threads 2; then
  check "affine-remap: summary names the scheme" grep -q '(affine-remap)' "$OUT"
  check "affine-remap: run file layout" $CHECK layout ar.h5 --dim 3 --last-step 150
  check "affine-remap: stored config scheme" $CHECK config ar.h5 shear.scheme '"affine-remap"'
fi
# the same with sllod differs (the schemes are different equations of motion)
if expect_ok sllod md -c "$SMALL_TOML" --set md.steps=150 -o sl.h5 --threads 2; then
  check "sllod and affine-remap give different trajectories" \
    /usr/bin/python3 -c '
import h5py, numpy as np, sys
a = h5py.File("ar.h5")["/particles/all/position/value"][-1]
b = h5py.File("sl.h5")["/particles/all/position/value"][-1]
sys.exit(0 if not np.array_equal(a, b) else 1)'
fi
cd "$WORK" || exit 1

# ---- unsheared: shear.rate = 0 with md.steps --------------------------------
mkdir still && cd still || exit 1
if expect_ok still md -c "$SMALL_TOML" --set shear.rate=0 --set md.steps=200 -o st.h5 --summary-json st.json --threads 2; then
  check "unsheared: summary reports shear rate 0" grep -q 'shear rate 0/t0' "$OUT"
  check "unsheared: run file layout, zero strain, last step 200" $CHECK layout st.h5 --last-step 200 --unsheared
  check "unsheared: 200 steps in the JSON" /usr/bin/python3 -c '
import json, sys; sys.exit(0 if json.load(open("st.json"))["steps"] == 200 else 1)'
  check "unsheared: series every 2 steps up to 200" $CHECK series-steps st.h5 2 200 2
fi
cd "$WORK" || exit 1

# ---- --overwrite replaces an existing run --------------------------------------
cd run2d || exit 1
if [ -f r2.h5 ]; then
  old=$(sha256sum <r2.h5)
  if expect_ok overwrite md -c "$SMALL_TOML" --set system.dimension=2 --set system.volume_fraction=0.84 \
    --set md.steps=60 -o r2.h5 --summary-json r2.json --overwrite --threads 2; then
    check "--overwrite replaced the run file" test "$old" != "$(sha256sum <r2.h5)"
    check "--overwrite: new run file has the new length" $CHECK layout r2.h5 --dim 2 --last-step 60
  fi
fi
cd "$WORK" || exit 1

finish
