#!/usr/bin/env bash
# `granflow import lammps`: the dumps, logs and fix print series LAMMPS wrote
# (tests/data/lammps/in.sheared_dump.lmp: 3D and 2D, a tilted box with a
# flip, three frames, several runs in one log) become run files whose frames
# hold the dump's numbers (positions shifted and wrapped, the affine flow
# subtracted from the velocities at each particle's own y, the tilt as the
# offset, the strain unwrapped across the flip) and whose series holds the
# log's or the fix print file's; the provenance names the files, their
# hashes and the LAMMPS version. analyze, export, report and fssa read them. Round
# trip: a granflow md run written as a LAMMPS dump, log and series
# (lammps_dump_of_run.py) and imported gives the same frames and the same
# analyze and fssa numbers to 1e-12. Bad input: one line naming the file,
# the line and what is missing, and no output.
. "$(dirname "$0")/lib.sh" "$@"

LMP=$DATA/lammps
SMALL_TOML=$DATA/cli/small_3d.toml

# ---- the 3D dump with its thermo log -------------------------------------------------
if expect_ok imp3 import lammps "$LMP/sheared_3d.dump" --log "$LMP/log.sheared_3d.lammps" -o imp3.h5; then
  check "import reports frames and samples" grep -q "3 frames (steps 0 to 240" "$OUT"
  check "import says the affine flow was subtracted" grep -q "affine flow .* was subtracted" "$OUT"
  check "3D frames equal the dump, series equal the log" /usr/bin/python3 - imp3.h5 "$LMP" 3 log <<'PY'
import hashlib, sys, tomllib
import h5py, numpy as np
sys.path.insert(0, sys.argv[2])
run, lmp, d, source = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]

def read_dump(path):
    frames, lines, i = [], open(path).read().split("\n"), 0
    while i < len(lines) and lines[i].startswith("ITEM: TIMESTEP"):
        step, n = int(lines[i + 1]), int(lines[i + 3])
        b = [list(map(float, lines[i + 5 + k].split())) for k in range(3)]
        cols = lines[i + 8].split()[2:]
        rows = np.array([list(map(float, l.split())) for l in lines[i + 9:i + 9 + n]])
        rows = rows[np.argsort(rows[:, cols.index("id")])]
        frames.append((step, b, cols, rows))
        i += 9 + n
    return frames

def read_log(path):
    blocks, cur = [], None
    for l in open(path):
        t = l.split()
        if t and t[0] == "Step":
            cur = {"cols": t, "rows": []}; blocks.append(cur); continue
        if cur is not None:
            try:
                v = [float(x) for x in t]
                if len(v) == len(cur["cols"]): cur["rows"].append(v); continue
            except ValueError:
                pass
            cur = None
    return blocks

tag = "3d" if d == 3 else "2d"
frames = read_dump(f"{lmp}/sheared_{tag}.dump")
log = open(f"{lmp}/log.sheared_{tag}.lammps").read()
erate = float([l for l in log.split("\n") if l.startswith("fix") and "erate" in l and "$" not in l][0].split()[7])
dt = float([l for l in log.split("\n") if l.startswith("timestep") and "$" not in l][0].split()[1])
f = h5py.File(run, "r")
L = float(f["granflow"].attrs["box_length"])
prov = f["granflow/provenance"].attrs
def text(v): return v.decode() if isinstance(v, bytes) else str(v)
assert text(prov["mode"]) == "md"
assert text(prov["lammps_version"]) == "29 Sep 2021 - Update 2", text(prov["lammps_version"])
assert text(prov["import_dump_sha256"]) == hashlib.sha256(open(f"{lmp}/sheared_{tag}.dump", "rb").read()).hexdigest()
assert "kinetic_energy" in text(prov["import_unknown"])
cfg = tomllib.loads(text(f["granflow/provenance/config"][()]))
assert cfg["system"]["dimension"] == d and cfg["system"]["particles"] == 256
eta = np.sqrt(2.0 / ((np.pi / -np.log(0.7)) ** 2 + 1.0))
assert abs(cfg["shear"]["rate"] - 1e-2) < 1e-9, cfg["shear"]["rate"]
pos, vel = f["particles/all/position/value"][()], f["particles/all/velocity/value"][()]
strain, offset = f["observables/strain/value"][()], f["observables/lees_edwards_offset/value"][()]
assert pos.shape == (3, 256, d), pos.shape
assert list(f["particles/all/position/step"][()]) == [0, 120, 240]
xy_prev, cont = None, 0.0
for k, (step, b, cols, rows) in enumerate(frames):
    xy = b[0][2]
    lx = (b[0][1] - max(0, xy)) - (b[0][0] - min(0, xy))
    assert abs(L - lx) < 1e-12 * L
    cont = xy if xy_prev is None else cont + (xy - xy_prev) - L * np.round((xy - xy_prev) / L)
    xy_prev = xy
    assert abs(strain[k] - cont / L) < 1e-14, (k, strain[k], cont / L)
    assert abs(offset[k] - (xy - L * np.floor(xy / L + 0.5))) < 1e-14
    if "x" in cols:
        r = rows[:, [cols.index(a) for a in "xyz"[:d]]]
    else:  # scaled: lo + s_x a + s_y b
        s = rows[:, [cols.index(a) for a in ("xs", "ys")]]
        r = np.stack([s[:, 0] * L + s[:, 1] * xy, s[:, 1] * L], axis=1)
    v = rows[:, [cols.index("v" + a) for a in "xyz"[:d]]].copy()
    v[:, 0] -= erate * r[:, 1]  # the affine flow at the dumped y (ylo = 0 here)
    assert np.array_equal(vel[k], v), np.abs(vel[k] - v).max()
    # Positions: the same point of the lattice (wrapped), to round-off.
    dr = pos[k] - r
    ny = np.round(dr[:, 1] / L)
    dr[:, 1] -= ny * L; dr[:, 0] -= ny * offset[k]
    dr[:, 0] -= L * np.round(dr[:, 0] / L)
    if d == 3: dr[:, 2] -= L * np.round(dr[:, 2] / L)
    assert np.abs(dr).max() < 1e-12, np.abs(dr).max()
    sx = (pos[k][:, 0] - offset[k] * pos[k][:, 1] / L) / L  # wrapped: fractional coordinates in [0, 1)
    assert sx.min() >= 0 and sx.max() < 1 and pos[k][:, 1:].min() >= 0 and pos[k][:, 1:].max() < L
    rad = rows[:, cols.index("radius")] if "radius" in cols else rows[:, cols.index("diameter")] / 2
    assert np.array_equal(f["particles/all/radius"][()], rad)
assert abs(strain[2] - erate * dt * 240) < 1e-9, (strain[2], erate * dt * 240)  # the flip unwrapped
assert abs(f["particles/all/position/time"][()][2] - 240 * dt) < 1e-12
# The series: the last two thermo blocks (after reset_timestep), step 120 once.
blocks = read_log(f"{lmp}/log.sheared_{tag}.lammps")[1:]
rows = blocks[0]["rows"] + blocks[1]["rows"][1:]
cols = blocks[0]["cols"]
g = f["granflow/series"]
assert list(g["step"][()]) == [int(r[0]) for r in rows] == list(range(0, 250, 10))
norm = 256 if d == 2 else 1  # 2D: LAMMPS lj's default thermo_modify norm yes
if source == "log":
    assert np.array_equal(g["potential_energy"][()], np.array([r[cols.index("PotEng")] for r in rows]) * norm)
else:
    printed = [l.split() for l in open(f"{lmp}/series_{tag}.txt") if not l.startswith("#")]
    e = {}
    for a, b in printed:
        e.setdefault(int(a), float(b))  # a step repeated at a run boundary: the first (the earlier run's end)
    assert np.array_equal(g["potential_energy"][()], np.array([e[s] for s in g["step"][()]]) * norm)
assert np.array_equal(g["shear_stress"][()], -np.array([r[cols.index("Pxy")] for r in rows]))
assert np.allclose(g["strain"][()], erate * dt * g["step"][()], rtol=0, atol=1e-12)
assert g["strain"][24] == strain[2] or abs(g["strain"][24] - strain[2]) < 1e-14
assert np.isnan(g["kinetic_energy"][()]).all()
PY
fi
if expect_ok analyze3 analyze imp3.h5 --fit-k-max 5.3 --threads 2 -o imp3.analysis.h5 --summary-json imp3.json; then
  check "analyze reads the imported run (3 snapshots)" grep -q '"snapshots": 3' imp3.json
fi
if expect_ok report3 report imp3.h5 imp3.analysis.h5 -o rep3 --quiet; then
  check "report of the imported run and its analysis" test -s rep3/index.html
fi
if expect_ok export3 export imp3.h5 --frame -1 -o imp3.xyz; then
  check "export of the imported run matches its last frame" $CHECK xyz imp3.xyz imp3.h5 -1
fi
expect_clean_error exists 'imp3\.h5.*--overwrite' import lammps "$LMP/sheared_3d.dump" --log "$LMP/log.sheared_3d.lammps" -o imp3.h5
expect_ok overwrite import lammps "$LMP/sheared_3d.dump" --log "$LMP/log.sheared_3d.lammps" -o imp3.h5 --overwrite --quiet
check "--quiet prints nothing" test ! -s "$OUT"
if expect_ok units import lammps "$LMP/sheared_3d.dump" --log "$LMP/log.sheared_3d.lammps" --length-unit 2 --time-unit 4 \
  -o units.h5; then
  check "--length-unit: a small radius other than 0.5 is reported" grep -q "small radius is 0.25" "$OUT"
  check "--length-unit 2 --time-unit 4: lengths / 2, velocities and stresses x 2, energies and times / 4, the same strain" /usr/bin/python3 -c '
import h5py, numpy as np, sys
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
assert b["granflow"].attrs["box_length"] == a["granflow"].attrs["box_length"] / 2
assert np.array_equal(b["particles/all/radius"][()], a["particles/all/radius"][()] / 2)
assert np.allclose(b["particles/all/velocity/value"][()], a["particles/all/velocity/value"][()] * 2, rtol=1e-13, atol=1e-15)
assert np.allclose(b["granflow/series/potential_energy"][()], a["granflow/series/potential_energy"][()] / 4, rtol=1e-15)
assert np.allclose(b["granflow/series/shear_stress"][()], a["granflow/series/shear_stress"][()] * 2, rtol=1e-14)
assert np.array_equal(b["observables/strain/value"][()], a["observables/strain/value"][()])
assert np.allclose(b["particles/all/position/time"][()], a["particles/all/position/time"][()] / 4, rtol=1e-15)' imp3.h5 units.h5
fi

# ---- the 2D dump (xs ys, diameter) with its fix print series and log ----------------------
if expect_ok imp2 import lammps "$LMP/sheared_2d.dump" --series "$LMP/series_2d.txt" --log "$LMP/log.sheared_2d.lammps" \
  -o imp2.h5; then
  check "2D frames equal the dump, series equal the fix print file" /usr/bin/python3 - imp2.h5 "$LMP" 2 series \
    < <(sed -n '/^  check "3D frames/,/^PY$/p' "$CLI_DIR/test_import.sh" | sed '1d;$d')
fi
if expect_ok imp2s import lammps "$LMP/sheared_2d.dump" --series "$LMP/series_2d.txt" --rate 0.062682075397635289571 \
  --timestep 0.0447142514568299 --energy-per-atom yes -o imp2s.h5; then
  check "a fix print series alone: no shear stress, said so" grep -q "no shear stress" "$OUT"
  check "  ... the strain from the rate and the time step" /usr/bin/python3 -c '
import h5py, numpy as np, sys
f = h5py.File(sys.argv[1]); g = f["granflow/series"]
assert np.isnan(g["shear_stress"][()]).all()
assert np.allclose(g["strain"][()], 0.062682075397635289571 * 0.0447142514568299 * g["step"][()], atol=1e-12)
assert "unknown (no log)" in f["granflow/provenance"].attrs["lammps_version"].decode()' imp2s.h5
fi
expect_ok analyze2 analyze imp2.h5 --threads 2 -o imp2.analysis.h5

# ---- bad input: one line naming the file, the line and what is missing ---------------------
D3=$LMP/sheared_3d.dump
sed '9s/ radius$/ mass/' "$D3" >norad.dump
expect_clean_error no-radius 'norad\.dump:9:.*radius or diameter' import lammps norad.dump --rate 0.06 -o bad.h5
sed '9s/ vx vy vz//' "$D3" >novel.dump
expect_clean_error no-velocity 'novel\.dump:9:.*vx, vy, vz' import lammps novel.dump --rate 0.06 -o bad.h5
head -n 700 "$D3" >cut.dump
expect_clean_error cut-frame 'cut\.dump:700:.*incomplete' import lammps cut.dump --rate 0.06 -o bad.h5
sed '532s/^240$/360/' "$D3" >gap.dump
expect_clean_error missing-frame 'gap\.dump:531:.*every 120 steps: a frame is missing' import lammps gap.dump --rate 0.06 -o bad.h5
expect_ok allow-gaps import lammps gap.dump --rate 0.06 --allow-gaps -o gap.h5 --quiet
sed '269s/^256$/255/' "$D3" >count.dump
expect_clean_error atom-count 'count\.dump:269:.*255 atoms.*must not change' import lammps count.dump --rate 0.06 -o bad.h5
sed '270s/pp pp pp/pp fm pp/' "$D3" >wall.dump
expect_clean_error non-periodic 'wall\.dump:270:.*along y.*not periodic' import lammps wall.dump --rate 0.06 -o bad.h5
sed 's/PotEng/PE/' "$LMP/log.sheared_3d.lammps" >noenergy.lammps
header=$(grep -n '^Step' noenergy.lammps | sed -n 2p | cut -d: -f1)
expect_clean_error no-energy "noenergy\\.lammps:$header:.*no 'PotEng'" import lammps "$D3" --log noenergy.lammps -o bad.h5
expect_clean_error no-rate '--rate' import lammps "$D3" -o bad.h5
expect_clean_error no-dump 'nope\.dump' import lammps nope.dump --rate 0.06 -o bad.h5
expect_clean_error bad-velocities 'velocities' import lammps "$D3" --rate 0.06 --velocities weird -o bad.h5
expect_clean_error not-a-dump 'log\.sheared_3d\.lammps:1:.*ITEM: TIMESTEP' import lammps "$LMP/log.sheared_3d.lammps" --rate 0.06 -o bad.h5
expect_clean_error no-subcommand 'subcommand' import "$D3" -o bad.h5
check "no output was left by the bad inputs" test ! -e bad.h5

# ---- round trip: granflow md -> LAMMPS dump, log and series -> import ----------------------
for dim in 3 2; do
  extra=()
  [ "$dim" = 2 ] && extra=(--set system.dimension=2 --set system.volume_fraction=0.84)
  expect_ok "md$dim" md -c "$SMALL_TOML" "${extra[@]}" --set output.sample_every=1 --set md.steps=1000 \
    --set output.snapshot_every=0.25 -o "run$dim.h5" --threads 2 --quiet || continue
  gd=$(/usr/bin/python3 -c 'import numpy as np; print(repr(0.01 / np.sqrt(2.0 / ((np.pi / -np.log(0.7)) ** 2 + 1.0))))')
  dt=$(/usr/bin/python3 -c 'import h5py, sys, tomllib; print(repr(tomllib.loads(h5py.File(sys.argv[1])["granflow/provenance/config"][()].decode())["md"]["dt"]))' "run$dim.h5")
  if [ "$dt" = "0.0" ]; then
    dt=$(/usr/bin/python3 -c 'import h5py, sys; t = h5py.File(sys.argv[1])["granflow/series/time"][()]; s = h5py.File(sys.argv[1])["granflow/series/step"][()]; print(repr((t[-1] - t[0]) / (s[-1] - s[0])))' "run$dim.h5")
  fi
  # Two dumps: lab-frame velocities du + gammadot y (the import subtracts the
  # flow again: du to round-off) and the nonaffine velocities themselves
  # (RATE 0 and --velocities nonaffine: the frames come back bit for bit).
  check "write run$dim.h5 as LAMMPS dumps" /usr/bin/python3 "$CLI_DIR/lammps_dump_of_run.py" "run$dim.h5" "rt$dim.dump" \
    "rt$dim.series" "rt$dim.log" "$gd"
  check "  ... (nonaffine)" /usr/bin/python3 "$CLI_DIR/lammps_dump_of_run.py" "run$dim.h5" "rn$dim.dump" \
    "rn$dim.series" "rn$dim.log" 0
  expect_ok "rt$dim" import lammps "rt$dim.dump" --log "rt$dim.log" --rate "$gd" --timestep "$dt" --steady-strain 0.1 \
    -o "rt$dim.h5" || continue
  expect_ok "rn$dim" import lammps "rn$dim.dump" --series "rn$dim.series" --log "rn$dim.log" --rate "$gd" \
    --timestep "$dt" --velocities nonaffine --steady-strain 0.1 -o "rn$dim.h5" || continue
  check "round trip $dim""D: the same frames and series" /usr/bin/python3 - "run$dim.h5" "rt$dim.h5" "rn$dim.h5" <<'PY'
import sys, h5py, numpy as np
a = h5py.File(sys.argv[1])
for name, exact in ((sys.argv[2], False), (sys.argv[3], True)):
    b = h5py.File(name)
    for p in ["particles/all/position/value", "particles/all/velocity/value", "observables/strain/value",
              "observables/lees_edwards_offset/value", "particles/all/radius", "particles/all/species",
              "particles/all/position/step", "particles/all/position/time", "granflow/series/step",
              "granflow/series/potential_energy", "granflow/series/shear_stress", "granflow/series/strain"]:
        x, y = a[p][()], b[p][()]
        assert x.shape == y.shape, (name, p, x.shape, y.shape)
        err = np.abs(x - y).max() / max(1e-300, np.abs(x).max())
        assert err < 1e-12, (name, p, err)
        if exact and p in ("particles/all/position/value", "particles/all/velocity/value",
                           "observables/lees_edwards_offset/value", "granflow/series/potential_energy"):
            assert np.array_equal(x, y), (name, p, err)
    assert a["granflow"].attrs["box_length"] == b["granflow"].attrs["box_length"]
PY
  fit=(--fit-k-max 5.3)
  [ "$dim" = 2 ] && fit=()
  expect_ok "an$dim" analyze "run$dim.h5" "${fit[@]}" --threads 2 -o "a$dim.h5" --summary-json "a$dim.json" || continue
  expect_ok "ar$dim" analyze "rt$dim.h5" "${fit[@]}" --threads 2 -o "ar$dim.h5" --summary-json "ar$dim.json" || continue
  expect_ok "anr$dim" analyze "rn$dim.h5" "${fit[@]}" --threads 2 -o "anr$dim.h5" --summary-json "anr$dim.json" || continue
  expect_ok "fs$dim" fssa "run$dim.h5" --bootstrap 5 -o "f$dim.h5" --summary-json "f$dim.json" --quiet || continue
  expect_ok "fr$dim" fssa "rt$dim.h5" --bootstrap 5 -o "fr$dim.h5" --summary-json "fr$dim.json" --quiet || continue
  # The nonaffine import: analyze and fssa equal to 1e-12. The lab-frame one:
  # everything to 1e-12 but the iterative power-law fits of the spectrum
  # (spectrum_exponent*, spectrum_windows), whose optimiser stops within its
  # tolerance of the optimum: a change of 1e-17 in the velocities moves it by
  # about 1e-9 (its jackknife stderr by 1e-6), so they are held to 1e-5.
  check "round trip $dim""D: analyze and fssa agree to 1e-12" /usr/bin/python3 - "a$dim.json" "anr$dim.json" "f$dim.json" \
    "fr$dim.json" "ar$dim.json" <<'PY'
import json, math, sys
def walk(x, y, where, out, loose):
    if isinstance(x, dict):
        assert set(x) == set(y), (where, set(x) ^ set(y))
        for k in x:
            if any(w in k for w in ("time", "seconds", "path", "input", "output", "file", "created", "command")):
                continue
            walk(x[k], y[k], f"{where}.{k}", out, loose)
    elif isinstance(x, list):
        assert len(x) == len(y), (where, len(x), len(y))
        for i, (u, v) in enumerate(zip(x, y)): walk(u, v, f"{where}[{i}]", out, loose)
    elif isinstance(x, (int, float)) and not isinstance(x, bool):
        if isinstance(x, float) and math.isnan(x): assert math.isnan(y), where; return
        err = abs(x - y) / max(abs(x), 1e-300) if x != y else 0.0
        tol = 1e-5 if any(w in where for w in loose) else 1e-12
        out.append((err, where))
        assert err <= tol, (where, x, y, err)
    else:
        assert x == y, (where, x, y)
for a, b, loose in ((sys.argv[1], sys.argv[2], ()), (sys.argv[3], sys.argv[4], ()),
                    (sys.argv[1], sys.argv[5], (".spectrum_exponent", ".spectrum_windows["))):
    out = []
    walk(json.load(open(a)), json.load(open(b)), b, out, loose)
    assert len(out) > 10, out
    print(f"{b}: {len(out)} numbers, largest relative difference {max(out)[0]:.2e} at {max(out)[1]}")
PY
done
finish
