#!/usr/bin/python3
"""Checks of granflow output files for the CLI tests (needs h5py + numpy).

Run with /usr/bin/python3 (the python3 first on PATH may lack h5py).
Each sub-command prints one line per failed check and exits 1 if any failed.

  layout RUN.h5 [--dim D] [--particles N] [--last-step S] [--unsheared]
  summary S.json [--steady]           keys of a --summary-json file
  same A.h5 B.h5                      last frame and series bit-for-bit equal
  xyz F.xyz RUN.h5 FRAME [--dim D]    an exported frame matches the run file
  initial RUN.h5 SOURCE KIND          a run started from SOURCE (xyz|run|checkpoint|lammps)
  finite CHECKPOINT.h5                every array of a checkpoint is finite
  config RUN.h5 KEY VALUE...          stored config has KEY = VALUE (TOML text)
  make-foreign OUT.h5                 writes an HDF5 file that is not a granflow file
  series-steps RUN.h5 FIRST LAST EVERY  /granflow/series/step is FIRST, FIRST+EVERY, ..., LAST
"""
import json
import math
import sys

import h5py
import numpy as np

failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL(check_run): " + msg)


def need(cond, msg):
    if not cond:
        fail(msg)
    return bool(cond)


def done():
    sys.exit(1 if failures else 0)


def opt(args, name, conv=str, default=None):
    if name in args:
        i = args.index(name)
        value = conv(args[i + 1])
        del args[i:i + 2]
        return value
    return default


def flag(args, name):
    if name in args:
        args.remove(name)
        return True
    return False


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def exists(f, path):
    return need(path in f, f"{f.filename}: missing {path}")


TENSORS = ["pressure_tensor", "pressure_tensor_kinetic", "pressure_tensor_elastic",
           "pressure_tensor_damping"]
SCALAR_OBS = ["strain", "lees_edwards_offset", "potential_energy", "shear_stress", "coordination"]
SERIES = ["step", "time", "strain", "potential_energy", "kinetic_energy", "pressure_tensor",
          "pressure", "shear_stress", "coordination"]


def layout(args):
    dim = opt(args, "--dim", int)
    particles = opt(args, "--particles", int)
    last_step = opt(args, "--last-step", int)
    unsheared = flag(args, "--unsheared")
    name = args[0]
    f = h5py.File(name, "r")
    # /h5md metadata
    if exists(f, "/h5md"):
        v = f["/h5md"].attrs.get("version")
        need(v is not None and list(np.asarray(v)) == [1, 1], f"/h5md version is {v}, expected [1, 1]")
        for g in ("author", "creator"):
            if exists(f, "/h5md/" + g):
                need(len(text(f["/h5md/" + g].attrs.get("name", ""))) > 0, f"/h5md/{g} has no name")
        if "/h5md/creator" in f:
            need(text(f["/h5md/creator"].attrs.get("name", "")) == "granflow", "/h5md/creator name is not granflow")
            need(len(text(f["/h5md/creator"].attrs.get("version", ""))) > 0, "/h5md/creator has no version")
    # particles
    P = "/particles/all"
    for sub in ("position", "velocity"):
        for part in ("value", "step", "time"):
            exists(f, f"{P}/{sub}/{part}")
    for path in (f"{P}/box/edges/value", f"{P}/species", f"{P}/radius", "/granflow/provenance"):
        exists(f, path)
    for o in SCALAR_OBS + TENSORS:
        for part in ("value", "step", "time"):
            exists(f, f"/observables/{o}/{part}")
    for s in SERIES:
        exists(f, f"/granflow/series/{s}")
    if failures:
        return
    d = int(f[f"{P}/box"].attrs["dimension"])
    if dim is not None:
        need(d == dim, f"box dimension {d}, expected {dim}")
    pos = f[f"{P}/position/value"]
    vel = f[f"{P}/velocity/value"]
    frames, n = pos.shape[0], pos.shape[1]
    need(frames >= 1, "no frames stored")
    need(pos.shape == (frames, n, d), f"position shape {pos.shape}, expected ({frames}, {n}, {d})")
    need(vel.shape == pos.shape, f"velocity shape {vel.shape} != position shape {pos.shape}")
    if particles is not None:
        need(n == particles, f"{n} particles stored, expected {particles}")
    need(f[f"{P}/species"].shape == (n,), f"species shape {f[P + '/species'].shape}")
    need(f[f"{P}/radius"].shape == (n,), f"radius shape {f[P + '/radius'].shape}")
    species = f[f"{P}/species"][()]
    radius = f[f"{P}/radius"][()]
    need(set(np.unique(species)).issubset({0, 1}), f"species values {np.unique(species)}")
    need(np.all(radius > 0), "a radius is not positive")
    L = float(f["/granflow"].attrs["box_length"])
    need(L > 0 and math.isfinite(L), f"box_length {L}")
    edges = f[f"{P}/box/edges/value"][()]
    need(edges.shape == (frames, d, d), f"box/edges/value shape {edges.shape}, expected ({frames}, {d}, {d})")
    off = f["/observables/lees_edwards_offset/value"][()]
    need(off.shape == (frames,), f"lees_edwards_offset shape {off.shape}")
    if edges.shape == (frames, d, d) and off.shape == (frames,):
        for k in range(frames):
            need(edges[k][1][0] == off[k], f"frame {k}: edges[1][0] = {edges[k][1][0]} != offset {off[k]}")
            need(all(edges[k][a][a] == L for a in range(d)), f"frame {k}: edges diagonal {np.diag(edges[k])} != L = {L}")
            offdiag = [edges[k][a][b] for a in range(d) for b in range(d) if a != b and (a, b) != (1, 0)]
            need(all(x == 0 for x in offdiag), f"frame {k}: unexpected tilt in edges {edges[k].tolist()}")
    for o in SCALAR_OBS:
        need(f[f"/observables/{o}/value"].shape == (frames,), f"/observables/{o}/value shape {f['/observables/' + o + '/value'].shape}")
    tensors = {}
    for t in TENSORS:
        tensors[t] = f[f"/observables/{t}/value"][()]
        need(tensors[t].shape == (frames, d, d), f"/observables/{t}/value shape {tensors[t].shape}")
    if all(t.shape == (frames, d, d) for t in tensors.values()):
        parts = tensors["pressure_tensor_kinetic"] + tensors["pressure_tensor_elastic"] + tensors["pressure_tensor_damping"]
        total = tensors["pressure_tensor"]
        scale = max(np.abs(total).max(), 1e-300)
        need(np.allclose(parts, total, rtol=1e-10, atol=1e-12 * scale),
             f"kinetic + elastic + damping != pressure_tensor (max diff {np.abs(parts - total).max():.3g}, scale {scale:.3g})")
    # per-frame step/time agree across elements
    step0 = f[f"{P}/position/step"][()]
    need(step0.shape == (frames,), f"position/step shape {step0.shape}")
    for path in [f"{P}/velocity", f"{P}/box/edges"] + [f"/observables/{o}" for o in SCALAR_OBS + TENSORS]:
        need(np.array_equal(f[path + "/step"][()], step0), f"{path}/step differs from position/step")
        need(np.array_equal(f[path + "/time"][()], f[f"{P}/position/time"][()]), f"{path}/time differs from position/time")
    need(np.all(np.diff(step0) > 0), f"frame steps not increasing: {step0.tolist()[:10]}")
    if last_step is not None:
        need(int(step0[-1]) == last_step, f"last frame's step {step0[-1]}, expected the run's last step {last_step}")
    # everything finite
    for arr, what in ((pos[()], "position"), (vel[()], "velocity"), (edges, "edges")):
        need(np.all(np.isfinite(arr)), f"{what} has non-finite values")
    # positions inside the box (wrapped); y (and z) in [0, L], x in the sheared cell
    p = pos[()]
    tol = 1e-9 * L
    need(np.all(p[:, :, 1:] >= -tol) and np.all(p[:, :, 1:] <= L + tol),
         f"positions not wrapped in y/z: min {p[:, :, 1:].min()}, max {p[:, :, 1:].max()}, L {L}")
    # series
    ser = f["/granflow/series"]
    m = ser["step"].shape[0]
    need(m >= 1, "/granflow/series is empty")
    for s in SERIES:
        shape = ser[s].shape
        want = (m, d, d) if s == "pressure_tensor" else (m,)
        need(shape == want, f"/granflow/series/{s} shape {shape}, expected {want}")
        need(np.all(np.isfinite(ser[s][()])), f"/granflow/series/{s} has non-finite values")
    steps = ser["step"][()]
    need(np.all(np.diff(steps) > 0), "series steps are not increasing")
    if last_step is not None and m:
        need(steps[-1] <= last_step, f"series last step {steps[-1]} > run's last step {last_step}")
    strain = ser["strain"][()]
    if unsheared:
        need(np.all(strain == 0), f"unsheared run has strain up to {np.abs(strain).max()}")
        need(np.all(off == 0), f"unsheared run has offsets {off.tolist()}")
    else:
        need(np.all(np.diff(strain) > 0), "series strain not increasing in a sheared run")
    need(np.all(ser["coordination"][()] >= 0), "negative coordination")
    if m:
        ptr = ser["pressure_tensor"][()]
        pressure = ser["pressure"][()]
        trace = np.trace(ptr, axis1=1, axis2=2) / d
        need(np.allclose(trace, pressure, rtol=1e-9, atol=1e-14), "series pressure != trace(pressure_tensor)/d")
    # provenance
    prov = f["/granflow/provenance"]
    if exists(f, "/granflow/provenance/config"):
        cfg = text(prov["config"][()])
        for section in ("[system]", "[contact]", "[shear]", "[md]", "[packing]", "[output]"):
            need(section in cfg, f"provenance config lacks {section}")
        need(f"dimension = {d}" in cfg, "provenance config does not give the run's dimension")
    cv = text(prov.attrs.get("code_version", ""))
    need(len(cv) > 0, "provenance has no code_version")
    need(text(f["/h5md/creator"].attrs.get("version", "")) == cv, "h5md creator version != provenance code_version")
    need(len(text(prov.attrs.get("command_line", ""))) > 0, "provenance has no command_line")


def summary(args):
    steady = flag(args, "--steady")
    with open(args[0]) as fh:
        j = json.load(fh)
    for key in ("atom_steps_per_second", "steps", "wall_seconds"):
        v = j.get(key)
        need(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0,
             f"summary {key} = {v!r}, expected a finite number > 0")
    for name in ("shear_stress", "pressure", "coordination"):
        for key in (f"mean_{name}", f"mean_{name}_stderr"):
            need(key in j, f"summary has no {key}")
            if not steady:
                continue
            v = j.get(key)
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            need(ok, f"summary {key} = {v!r}, expected a finite number")
            if ok and key.endswith("_stderr"):
                need(v >= 0, f"summary {key} = {v} < 0")
            if ok and name in ("pressure", "coordination"):
                need(v > 0, f"summary {key} = {v}, expected > 0")


def same(args):
    a, b = h5py.File(args[0], "r"), h5py.File(args[1], "r")
    P = "/particles/all"
    for part in ("position", "velocity"):
        va, vb = a[f"{P}/{part}/value"], b[f"{P}/{part}/value"]
        need(va.shape == vb.shape, f"{part} shapes differ: {va.shape} vs {vb.shape}")
        if va.shape[0] and vb.shape[0]:
            la, lb = va[-1], vb[-1]
            if la.shape == lb.shape:
                ndiff = int(np.sum(la != lb))
                need(ndiff == 0, f"last-frame {part} differs in {ndiff} values (max |diff| {np.abs(la - lb).max():.3g})")
        need(np.array_equal(a[f"{P}/{part}/step"][()], b[f"{P}/{part}/step"][()]), f"{part}/step differs")
    for name in sorted(a["/granflow/series"].keys() | b["/granflow/series"].keys()):
        p = "/granflow/series/" + name
        if not (need(p in a, f"{args[0]} lacks {p}") and need(p in b, f"{args[1]} lacks {p}")):
            continue
        xa, xb = a[p][()], b[p][()]
        # NaN marks a value not sampled at that step (coordination_no_rattlers): equal when both are.
        same = xa.shape == xb.shape and np.array_equal(xa, xb, equal_nan=xa.dtype.kind == "f")
        need(same, f"{p} differs (shapes {xa.shape} vs {xb.shape})")
    for name in sorted(a["/observables"].keys()):
        p = f"/observables/{name}/value"
        need(p in b and np.array_equal(a[p][()], b[p][()]), f"{p} differs")


def read_xyz(path):
    with open(path) as fh:
        lines = fh.read().split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def parse_comment(line):
    out, i = {}, 0
    while i < len(line):
        while i < len(line) and line[i] == " ":
            i += 1
        if i >= len(line):
            break
        k = i
        while i < len(line) and line[i] not in "= ":
            i += 1
        key = line[k:i]
        if i < len(line) and line[i] == "=":
            i += 1
            if i < len(line) and line[i] == '"':
                e = line.index('"', i + 1)
                out[key] = line[i + 1:e]
                i = e + 1
            else:
                k = i
                while i < len(line) and line[i] != " ":
                    i += 1
                out[key] = line[k:i]
        else:
            out[key] = "T"
    return out


def xyz(args):
    dim = opt(args, "--dim", int, 3)
    path, run, frame = args[0], args[1], int(args[2])
    lines = read_xyz(path)
    f = h5py.File(run, "r")
    P = "/particles/all"
    pos = f[f"{P}/position/value"]
    n = pos.shape[1]
    frames = pos.shape[0]
    k = frame if frame >= 0 else frames + frame
    if not need(len(lines) == n + 2, f"{path}: {len(lines)} lines, expected N + 2 = {n + 2}"):
        return
    need(lines[0].strip() == str(n), f"{path}: line 1 is '{lines[0]}', expected {n}")
    kv = parse_comment(lines[1])
    # md frames carry velocities, aqs frames the nonaffine displacement.
    vector = "velocity" if f"{P}/velocity" in f else "displacement"
    column = "velo" if vector == "velocity" else "displacement"
    need(kv.get("Properties") == f"species:S:1:pos:R:3:{column}:R:3:radius:R:1",
         f"{path}: Properties={kv.get('Properties')}")
    L = float(f["/granflow"].attrs["box_length"])
    off = float(f["/observables/lees_edwards_offset/value"][k])
    lat = kv.get("Lattice", "").split()
    if need(len(lat) == 9, f"{path}: Lattice has {len(lat)} numbers"):
        lat = [float(x) for x in lat]
        a3z = L if dim == 3 else lat[8]
        want = [L, 0, 0, off, L, 0, 0, 0, a3z]
        need(lat == want, f"{path}: Lattice {lat}, expected {want}")
    need(int(kv.get("Step", "-1")) == int(f[f"{P}/position/step"][k]),
         f"{path}: Step={kv.get('Step')}, run file frame {k} has step {f[P + '/position/step'][k]}")
    rows = [ln.split() for ln in lines[2:]]
    need(all(len(r) == 8 for r in rows), f"{path}: particle lines do not all have 8 columns")
    if failures:
        return
    species = f[f"{P}/species"][()]
    radius = f[f"{P}/radius"][()]
    p = pos[k]
    v = f[f"{P}/{vector}/value"][k]
    lab = np.array([r[0] for r in rows])
    xp = np.array([[float(x) for x in r[1:4]] for r in rows])
    xv = np.array([[float(x) for x in r[4:7]] for r in rows])
    xr = np.array([float(r[7]) for r in rows])
    need(np.array_equal(lab, np.where(species == 0, "S", "L")), f"{path}: species labels differ from the run file")
    need(np.array_equal(xp[:, :dim], p), f"{path}: positions differ from frame {k} (max {np.abs(xp[:, :dim] - p).max():.3g})")
    need(np.array_equal(xv[:, :dim], v), f"{path}: {vector} differs from frame {k}")
    if dim == 2:
        need(np.all(xp[:, 2] == 0) and np.all(xv[:, 2] == 0), f"{path}: 2D file has z != 0")
    need(np.array_equal(xr, radius), f"{path}: radii differ from the run file")


def initial(args):
    run, source, kind = args
    f = h5py.File(run, "r")
    P = "/particles/all"
    p0 = f[f"{P}/position/value"][0]
    n, d = p0.shape
    L = float(f["/granflow"].attrs["box_length"])
    radius = f[f"{P}/radius"][()]
    if kind == "xyz":
        lines = read_xyz(source)
        kv = parse_comment(lines[1])
        lat = [float(x) for x in kv["Lattice"].split()]
        rows = [ln.split() for ln in lines[2:]]
        need(n == len(rows), f"run has {n} particles, xyz {len(rows)}")
        need(L == lat[0], f"run box {L}, xyz box {lat[0]}")
        need(np.array_equal(radius, np.array([float(r[7]) for r in rows])), "radii differ from the xyz")
        xp = np.array([[float(x) for x in r[1:1 + d]] for r in rows])
        need(np.allclose(p0, xp, rtol=0, atol=1e-9 * L), f"first frame positions differ from the xyz (max {np.abs(p0 - xp).max():.3g})")
        need(float(f["/observables/lees_edwards_offset/value"][0]) == float(kv["LeesEdwardsOffset"]) or
             math.isclose(float(f["/observables/lees_edwards_offset/value"][0]) % L, float(kv["LeesEdwardsOffset"]) % L, abs_tol=1e-9 * L),
             "first frame offset differs from the xyz")
    elif kind in ("run", "checkpoint"):
        g = h5py.File(source, "r")
        if kind == "run":
            sp = g[f"{P}/position/value"][-1]
            sr = g[f"{P}/radius"][()]
            sl = float(g["/granflow"].attrs["box_length"])
        else:
            c = g["/granflow/checkpoint"]
            order = np.argsort(c["tag"][()])
            sp = c["position"][()][order]
            sr = c["radius"][()][order]
            sl = float(c.attrs["box_length"])
        need(n == sp.shape[0], f"run has {n} particles, source {sp.shape[0]}")
        need(L == sl, f"run box {L}, source box {sl}")
        need(np.array_equal(radius, sr), "radii differ from the source")
        if sp.shape == p0.shape:
            # positions may be re-wrapped into the box; compare modulo the periodic cell
            dx = p0 - sp
            dx[:, 1:] -= L * np.round(dx[:, 1:] / L)
            dx[:, 0] -= L * np.round(dx[:, 0] / L)
            need(np.abs(dx).max() <= 1e-9 * L + 1e-9, f"first frame positions differ from the source (max {np.abs(dx).max():.3g})")
    elif kind == "lammps":
        with open(source) as fh:
            words = [ln.split("#")[0].split() for ln in fh]
        count = next(int(w[0]) for w in words if len(w) == 2 and w[1] == "atoms")
        xlo, xhi = next((float(w[0]), float(w[1])) for w in words if len(w) == 4 and w[2:] == ["xlo", "xhi"])
        need(n == count, f"run has {n} particles, the data file {count}")
        need(math.isclose(L, xhi - xlo, rel_tol=1e-12), f"run box {L}, data file box {xhi - xlo}")
    else:
        fail(f"unknown kind {kind}")


def finite(args):
    with h5py.File(args[0], "r") as f:
        c = f["/granflow/checkpoint"]
        for k in c.keys():
            arr = c[k][()]
            if isinstance(arr, np.ndarray) and arr.dtype.kind == "f":
                need(np.all(np.isfinite(arr)), f"{args[0]}: checkpoint {k} has {int(np.sum(~np.isfinite(arr)))} non-finite values (step {c.attrs.get('step')})")
        for k, v in c.attrs.items():
            if isinstance(v, (float, np.floating)):
                need(math.isfinite(v), f"{args[0]}: checkpoint attribute {k} = {v}")


def config(args):
    with h5py.File(args[0], "r") as f:
        cfg = text(f["/granflow/provenance/config"][()])
    section = None
    values = {}
    for line in cfg.splitlines():
        line = line.strip()
        if line.startswith("["):
            section = line.strip("[]")
        elif "=" in line and not line.startswith("#"):
            k, v = line.split("=", 1)
            values[f"{section}.{k.strip()}"] = v.strip()
    rest = args[1:]
    for key, want in zip(rest[::2], rest[1::2]):
        need(values.get(key) == want, f"stored config {key} = {values.get(key)}, expected {want}")


def make_foreign(args):
    with h5py.File(args[0], "w") as f:
        f.create_dataset("data", data=np.arange(10.0))
        f.create_group("particles").attrs["note"] = "not a granflow file"


def series_steps(args):
    first, last, every = int(args[1]), int(args[2]), int(args[3])
    with h5py.File(args[0], "r") as f:
        steps = f["/granflow/series/step"][()]
    want = np.arange(first, last + 1, every)
    need(np.array_equal(steps, want), f"series steps {steps[:3]}..{steps[-3:]} ({len(steps)}), expected {want[:3]}..{want[-3:]} ({len(want)})")


COMMANDS = {"layout": layout, "summary": summary, "same": same, "xyz": xyz, "initial": initial,
            "finite": finite, "config": config, "make-foreign": make_foreign, "series-steps": series_steps}

if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in COMMANDS:
        print(__doc__)
        sys.exit(2)
    try:
        COMMANDS[sys.argv[1]](sys.argv[2:])
    except Exception as e:  # a missing dataset etc. is a failed check, not a traceback
        fail(f"{sys.argv[1]} {' '.join(sys.argv[2:])}: {type(e).__name__}: {e}")
    done()
