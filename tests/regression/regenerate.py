#!/usr/bin/python3
"""Writes the regression reference set (tests/data/reference/) from the runs
of cases.py, made by GRANFLOW. Only for an intended change of physics: the
reference is what the regression test holds every later build to.

  regenerate.py GRANFLOW [--also GRANFLOW2 ...] [--out DIR]

--also: binaries built for other pair-kernel paths (e.g. -march=x86-64-v3
for AVX2, -march=x86-64 for scalar). Their md/aqs runs must agree with
GRANFLOW's within the checker's tolerances; their final-state hashes are
then stored beside GRANFLOW's, so the checker compares them bitwise too.
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402
import compare  # noqa: E402
import extract  # noqa: E402
import store  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_OUT = os.path.normpath(os.path.join(HERE, "..", "data", "reference"))
STATE_KINDS = ("md", "aqs")


def made_by(work):
    p = extract.provenance(os.path.join(work, "md_3d.h5"))
    return {k: p[k] for k in ("code_version", "pair_kernel", "compiler")}


def records(granflow, work):
    """Runs every case in `work` and returns name -> reference record."""
    cases.run_all(granflow, work)
    who = made_by(work)
    out = {}
    inputs = {n: cases.command_text(n) for n, (kind, _) in cases.CASES.items() if kind == "input"}
    for name, (kind, _) in cases.CASES.items():
        if kind == "input":
            continue
        rec = {"case": name, "command": cases.command_text(name), "made_by": who,
               "regenerate": store.REGENERATE}
        if kind in STATE_KINDS:
            rec["config"] = extract.provenance(os.path.join(work, name + ".h5"))["config"]
        if kind == "fssa":
            rec["inputs"] = inputs
        q = extract.quantities(kind, work, name)
        if "final_state" in q:
            q["final_state"]["sha256"] = {who["pair_kernel"]: q["final_state"]["sha256"]}
        rec.update(q)
        out[name] = rec
    return out


def add_kernel(reference, granflow, work):
    """Runs the md/aqs cases with another binary; checks them against the
    reference and stores their hashes under that binary's kernel path."""
    names = [n for n, (kind, _) in cases.CASES.items() if kind in STATE_KINDS]
    cases.run_all(granflow, work, names)
    kernel = made_by(work)["pair_kernel"]
    report = compare.Report()
    for name in names:
        kind = cases.CASES[name][0]
        new = extract.quantities(kind, work, name)
        stored = {k: v for k, v in reference[name].items() if k in new}
        compare.compare_case(report, name, stored, new, kernel)
        hashes = reference[name]["final_state"]["sha256"]
        if kernel in hashes and hashes[kernel] != new["final_state"]["sha256"]:
            sys.exit(f"regenerate: {granflow} (kernel path {kernel}) gives another final state of {name} than the "
                     "first binary of the same path: the runs are not reproducible")
        hashes[kernel] = new["final_state"]["sha256"]
    print("\n".join("    " + line for line in report.lines))
    if report.moved:
        sys.exit(f"regenerate: {granflow} (kernel path {kernel}) moved {report.moved} quantities beyond the "
                 "tolerances: fix that (or the tolerances) before storing a reference")
    print(f"  kernel path {kernel}: within tolerance; its hashes are stored")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("granflow")
    ap.add_argument("--also", nargs="*", default=[], metavar="GRANFLOW")
    ap.add_argument("--out", default=DEFAULT_OUT)
    a = ap.parse_args()
    for g in [a.granflow, *a.also]:
        if not os.access(g, os.X_OK):
            sys.exit(f"regenerate: granflow binary '{g}' is not executable")
    with tempfile.TemporaryDirectory(prefix="granflow_reference_") as tmp:
        try:
            print(f"regenerate: running the reference cases with {a.granflow}")
            reference = records(os.path.abspath(a.granflow), os.path.join(tmp, "main"))
            for i, g in enumerate(a.also):
                print(f"regenerate: the md/aqs cases with {g}")
                add_kernel(reference, os.path.abspath(g), os.path.join(tmp, f"also{i}"))
        except cases.RunError as e:
            sys.exit(f"regenerate: {e}")
    for name, rec in reference.items():
        store.write_case(a.out, name, rec)
    size = sum(os.path.getsize(store.path(a.out, n)) for n in reference)
    print(f"regenerate: wrote {len(reference)} files to {a.out} ({size / 1024:.0f} KiB)")


if __name__ == "__main__":
    main()
