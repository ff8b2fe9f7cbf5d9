#!/usr/bin/python3
"""How far a one-ulp change of the start moves the reference runs: the
measurement behind the checker's tolerances (tests/data/README.md).

  roundoff_growth.py GRANFLOW [--keep DIR]

For md_3d, md_2d and aqs_3d: runs the case, writes its first frame (the
relaxed start or first minimum) as extended XYZ, and reruns the case's shear from that file
twice: as written, and with every x coordinate moved by one ulp. Prints the
largest minimum-image distance between the two final states and the largest
relative change of each series (or AQS table) column and of the events.
Compare the kernel paths directly with check.py against a reference made by
another build: this is the worst case, a difference in every coordinate.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402
import compare  # noqa: E402
import extract  # noqa: E402


def from_file(args, start):
    """The case's arguments with the random start replaced by `start`."""
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
            if a.startswith(("system.seed=", "packing.")):
                continue
            out += ["--set", a]
        elif a == "--set":
            skip = True
        else:
            out.append(a)
    return out[:1] + ["--set", f'system.initial="{start}"'] + out[1:]


def write_start(run_file, dst, ulps):
    """Frame 0 of `run_file` as extended XYZ (3D lattice rows, zero velocity
    where the frame has none), every x moved by `ulps` ulps."""
    with h5py.File(run_file, "r") as f:
        P = "/particles/all"
        pos = f[P + "/position/value"][0]
        vel = f[P + "/velocity/value"][0] if P + "/velocity" in f else np.zeros_like(pos)
        edges = f[P + "/box/edges/value"][0]
        species = f[P + "/species"][()]
        radius = f[P + "/radius"][()]
        offset = f["/observables/lees_edwards_offset/value"][0]
        strain = f["/observables/strain/value"][0]
    d = pos.shape[1]
    for _ in range(ulps):
        pos[:, 0] = np.nextafter(pos[:, 0], np.inf)
    lattice = np.zeros((3, 3))
    lattice[:d, :d] = edges
    if d == 2:
        lattice[2, 2] = 1.0
    pad = (lambda v: list(v) + [0.0] * (3 - d))
    with open(dst, "w") as out:
        out.write(f"{len(pos)}\n")
        out.write(f'Lattice="{" ".join(repr(float(x)) for x in lattice.ravel())}" '
                  "Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1 "
                  f'pbc="T T {"T" if d == 3 else "F"}" Strain={strain!r} LeesEdwardsOffset={offset!r}\n')
        for s, x, v, r in zip(species, pos, vel, radius):
            cols = ["S" if s == 0 else "L", *map(repr, map(float, pad(x))), *map(repr, map(float, pad(v))), repr(float(r))]
            out.write(" ".join(cols) + "\n")


def run(granflow, work, args):
    p = subprocess.run([granflow, *args], cwd=work, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"roundoff_growth: granflow {' '.join(args)} exited {p.returncode}: {p.stderr.strip()[-300:]}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("granflow")
    ap.add_argument("--keep", metavar="DIR")
    a = ap.parse_args()
    granflow = os.path.abspath(a.granflow)
    work = a.keep or tempfile.mkdtemp(prefix="granflow_roundoff_")
    os.makedirs(work, exist_ok=True)
    for name in ("md_3d", "md_2d", "aqs_3d"):
        kind, args = cases.CASES[name]
        cases.run_all(granflow, work, [name], log=lambda _: None)
        for tag, ulps in (("start", 0), ("ulp", 1)):
            write_start(os.path.join(work, name + ".h5"), os.path.join(work, f"{name}.{tag}.xyz"), ulps)
        got = {}
        for tag in ("start", "ulp"):
            out = f"{name}.{tag}"
            rerun = from_file(args, f"{name}.{tag}.xyz")
            rerun[rerun.index("-o") + 1] = out + ".h5"
            run(granflow, work, rerun)
            got[tag] = extract.quantities(kind, work, out)
        s, u = got["start"]["final_state"], got["ulp"]["final_state"]
        dist = compare.min_image_distances(s["positions"], u["positions"], s["box_edges"])
        same = s["sha256"] == extract.final_state(os.path.join(work, name + ".h5"))["sha256"]
        print(f"{name}: final step {s['step']}, max distance {dist.max():.3g}, median {np.median(dist):.3g} "
              f"(the rerun from the unperturbed file is {'bitwise equal to' if same else 'not the same bits as'} "
              "the case)")
        for part in ("series", "steps", "events"):
            for key, col in got["start"].get(part, {}).items():
                report = compare.Report()
                compare.compare_column(report, f"{part}.{key}", col, got["ulp"][part][key], rtol=0.0)
                print("  " + report.lines[-1].replace("MOVED  ", "").replace("ok     ", ""))
    if not a.keep:
        subprocess.run(["rm", "-rf", work])


if __name__ == "__main__":
    main()
