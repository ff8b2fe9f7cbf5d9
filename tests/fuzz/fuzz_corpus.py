#!/usr/bin/env python3
"""A fuzz corpus of hostile inputs, made at test time from fixed seeds (no stored binaries).

    fuzz_corpus.py GRANFLOW TESTS_DATA_DIR [--timeout S] [--keep DIR]

Families (issue 25): byte flips and truncations of HDF5 run files; structured h5py edits
(deleted datasets, wrong shapes and dtypes, NaN/inf/huge/negative values in positions, box
edges, offsets, radii, species, strain and energy series); text edits of LAMMPS data and
extended XYZ files; bad command-line values. Each case runs one granflow mode and must end
cleanly: exit 0, 2, 3, 4 or 5 (never a signal, a timeout or 1), on failure exactly one line
on stderr with no crash or sanitizer report, no output file left behind, its input unchanged.
"""
import argparse
import hashlib
import os
import random
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

CLEAN = {0, 2, 3, 4, 5}
NOISE = ("AddressSanitizer", "runtime error:", "LeakSanitizer", "terminate called", "Segmentation", "std::",
         "what()", "HDF5-DIAG", "Traceback")


def sha(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()


class Corpus:
    def __init__(self, granflow, work, timeout):
        self.gf, self.work, self.timeout = granflow, work, timeout
        self.cases, self.failures = 0, []
        self.by_mode = {}

    def run(self, label, args, inputs, output=None):
        """One case: granflow ARGS with INPUTS that must stay unchanged and OUTPUT that must not be left on failure."""
        before = {p: sha(p) for p in inputs if os.path.exists(p)}
        if output and os.path.exists(output):
            os.remove(output)
        self.cases += 1
        self.by_mode[args[0]] = self.by_mode.get(args[0], 0) + 1
        env = dict(os.environ, OMP_WAIT_POLICY="PASSIVE", OMP_NUM_THREADS="1")
        try:
            p = subprocess.run([self.gf] + args, cwd=self.work, capture_output=True, text=True, errors="replace",
                               timeout=self.timeout, env=env)
        except subprocess.TimeoutExpired:
            self.failures.append(f"{label}: no answer within {self.timeout} s (granflow {' '.join(args)})")
            return
        why = []
        if p.returncode not in CLEAN:
            why.append(f"exit {p.returncode}")
        lines = [line for line in p.stderr.splitlines() if line.strip()]
        noise = [n for n in NOISE if n in p.stderr]
        if noise:
            why.append(f"crash or library noise ({', '.join(noise)})")
        if p.returncode != 0:
            if len(lines) != 1:
                why.append(f"{len(lines)} lines on stderr, not one")
            if output and os.path.exists(output):
                why.append(f"left its output {os.path.basename(output)}")
        for path, digest in before.items():
            if not os.path.exists(path) or sha(path) != digest:
                why.append(f"changed its input {os.path.basename(path)}")
        if why:
            first = lines[0][:160] if lines else ""
            self.failures.append(f"{label}: {'; '.join(why)} (granflow {' '.join(args)}) {first}")


def make_inputs(c, data):
    w = c.work
    def gf(*args):
        subprocess.run([c.gf, *args], cwd=w, check=True, capture_output=True)
    small = ["--set", "system.particles=64", "--quiet", "--threads", "1"]
    gf("md", *small, "--set", "md.steps=40", "--set", "shear.rate=0.01", "--set", "output.snapshot_every=0.05",
       "--set", "output.sample_every=2", "-o", "md.h5")
    gf("md", *small, "--set", "system.dimension=2", "--set", "system.volume_fraction=0.84", "--set", "md.steps=40",
       "--set", "shear.rate=0.01", "--set", "output.snapshot_every=0.05", "--set", "output.sample_every=2", "-o", "md2.h5")
    gf("aqs", *small, "--set", "aqs.strain=0.004", "--set", "aqs.strain_step=4e-4", "--set", "aqs.snapshot_every=2",
       "-o", "aqs.h5")
    gf("export", "md.h5", "-o", "md.xyz")
    shutil.copy(os.path.join(data, "lammps", "state_N256_phi0.66.data"), os.path.join(w, "state.data"))


ANALYZE = ["--k-max", "6", "--fit-k-max", "5", "--quiet", "--threads", "1"]


def consumers(name):
    """Commands that read a run file NAME, each with the output it would write."""
    return [(["analyze", name, "-o", "out.h5", *ANALYZE], "out.h5"),
            (["export", name, "-o", "out.xyz"], "out.xyz"),
            (["md", "--set", f'system.initial="{name}"', "--set", "md.steps=5", "--set", "shear.rate=0.01",
              "--quiet", "--threads", "1", "-o", "out.h5"], "out.h5"),
            (["fssa", name, "-o", "out.h5", "--bootstrap", "5", "--quiet"], "out.h5")]


def byte_mutations(c, rng):
    for source in ("md.h5", "aqs.h5"):
        data = open(os.path.join(c.work, source), "rb").read()
        for k in range(40):
            buf = bytearray(data)
            if k % 2:
                buf = buf[:rng.randrange(64, len(buf))]
                kind = f"truncated to {len(buf)}"
            else:
                # flips in the first 8 KiB (superblock, object headers), where they hurt most
                spots = [rng.randrange(0, min(len(buf), 8192)) for _ in range(rng.randint(1, 8))]
                for s in spots:
                    buf[s] ^= 1 << rng.randrange(8)
                kind = f"flipped at {spots}"
            name = f"bytes_{source}_{k}.h5"
            open(os.path.join(c.work, name), "wb").write(buf)
            args, out = consumers(name)[k % 4]
            c.run(f"{source} {kind}", args, [os.path.join(c.work, name)], os.path.join(c.work, out))


def structured_edits(c):
    paths = ["/particles/all/position/value", "/particles/all/velocity/value", "/particles/all/box/edges/value",
             "/observables/lees_edwards_offset/value", "/observables/strain/value", "/particles/all/radius",
             "/particles/all/species", "/granflow/series/potential_energy"]
    values = [np.nan, np.inf, -np.inf, 1e300, -1.0, 0.0]
    k = 0
    for source in ("md.h5", "md2.h5"):
        for path in paths:
            for v in values:
                name = f"edit_{k}.h5"
                k += 1
                shutil.copy(os.path.join(c.work, source), os.path.join(c.work, name))
                with h5py.File(os.path.join(c.work, name), "r+") as f:
                    d = f[path]
                    a = d[()]
                    if a.size == 0:
                        continue
                    if a.dtype.kind in "iu":
                        a.flat[0] = -1 if v < 0 else (0 if v == 0 or not np.isfinite(v) else 2)
                    else:
                        a.flat[a.size // 2] = v
                    d[...] = a
                args, out = consumers(name)[k % 4]
                c.run(f"{source} {path} = {v}", args, [os.path.join(c.work, name)], os.path.join(c.work, out))
        for path in paths:
            for how in ("delete", "scalar", "string", "reshaped"):
                name = f"edit_{k}.h5"
                k += 1
                shutil.copy(os.path.join(c.work, source), os.path.join(c.work, name))
                with h5py.File(os.path.join(c.work, name), "r+") as f:
                    a = f[path][()]
                    del f[path]
                    if how == "scalar":
                        f[path] = a.flat[0]
                    elif how == "string":
                        f[path] = np.bytes_("forty-two")
                    elif how == "reshaped":
                        f[path] = a.reshape(-1)[: max(1, a.size - 1)]
                args, out = consumers(name)[k % 4]
                c.run(f"{source} {path} {how}", args, [os.path.join(c.work, name)], os.path.join(c.work, out))
        for attr_path, attr in (("/granflow", "box_length"), ("/granflow", "format_version"),
                                ("/particles/all/box", "dimension"), ("/granflow/provenance", "mode")):
            for how in ("array", "delete", "nan"):
                name = f"edit_{k}.h5"
                k += 1
                shutil.copy(os.path.join(c.work, source), os.path.join(c.work, name))
                with h5py.File(os.path.join(c.work, name), "r+") as f:
                    g = f[attr_path]
                    old = g.attrs[attr]
                    del g.attrs[attr]
                    if how == "array":
                        g.attrs[attr] = [old, old, old] if not isinstance(old, (bytes, str)) else ["md", "aqs", "md"]
                    elif how == "nan":
                        g.attrs[attr] = np.nan
                args, out = consumers(name)[k % 4]
                c.run(f"{source} {attr_path}@{attr} {how}", args, [os.path.join(c.work, name)], os.path.join(c.work, out))


def text_edits(c, rng):
    junk = ["nan", "inf", "-1", "0", "1e400", "x", "9223372036854775807", "4294967296", "", "1 2"]
    for source in ("state.data", "md.xyz"):
        lines = open(os.path.join(c.work, source)).read().split("\n")
        for k in range(45):
            new = list(lines)
            i = rng.randrange(len(new))
            op = k % 4
            if op == 0:
                del new[i]
            elif op == 1:
                new.insert(i, new[i])
            elif op == 2:
                toks = new[i].split()
                if toks:
                    toks[rng.randrange(len(toks))] = rng.choice(junk)
                new[i] = " ".join(toks)
            else:
                new = new[:i]
            name = f"text_{k}_{source}"
            open(os.path.join(c.work, name), "w").write("\n".join(new))
            args = ["md", "--set", f'system.initial="{name}"', "--set", "md.steps=5", "--set", "shear.rate=0.01",
                    "--quiet", "--threads", "1", "-o", "out.h5"]
            c.run(f"{source} line {i} op {op}", args, [os.path.join(c.work, name)], os.path.join(c.work, "out.h5"))


def bad_values(c):
    values = ["nan", "inf", "-1", "0", "1e300", "1e-300", "abc", ""]
    options = [("analyze", ["md.h5", "-o", "out.h5", "--quiet"], ["--dr", "--k-max", "--fit-k-max", "--cg-cut",
                                                                   "--theta-c", "--r-max", "--nufft-tolerance",
                                                                   "--cluster-min-size", "--xi-r-min"]),
               ("fssa", ["md.h5", "-o", "out.h5", "--quiet"], ["--bootstrap", "--threshold", "--bins-per-decade",
                                                               "--confidence", "--steady-strain", "--threshold-multiple"]),
               ("export", ["md.h5", "-o", "out.xyz"], ["--frame"])]
    for mode, base, opts in options:
        for opt in opts:
            for v in values:
                out = "out.xyz" if mode == "export" else "out.h5"
                c.run(f"{mode} {opt} {v!r}", [mode, *base, opt, v], [os.path.join(c.work, "md.h5")],
                      os.path.join(c.work, out))
    for key in ("system.particles", "shear.rate", "shear.strain", "md.dt", "system.volume_fraction", "md.skin",
                "aqs.strain_step", "contact.restitution"):
        for v in values:
            c.run(f"md {key}={v!r}", ["md", "--set", f"{key}={v}", "--set", "md.steps=5", "--quiet", "-o", "out.h5"],
                  [], os.path.join(c.work, "out.h5"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("granflow")
    ap.add_argument("data")
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--keep")
    a = ap.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="granflow_fuzz_")
    os.makedirs(work, exist_ok=True)
    c = Corpus(os.path.abspath(a.granflow), work, a.timeout)
    try:
        make_inputs(c, os.path.abspath(a.data))
        rng = random.Random(25)  # the corpus is the same on every run
        byte_mutations(c, rng)
        structured_edits(c)
        text_edits(c, rng)
        bad_values(c)
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
    modes = ", ".join(f"{m} {n}" for m, n in sorted(c.by_mode.items()))
    print(f"fuzz corpus: {c.cases} cases ({modes}), {len(c.failures)} failed")
    for f in c.failures:
        print("FAIL:", f)
    sys.exit(1 if c.failures or c.cases < 300 else 0)


if __name__ == "__main__":
    main()
