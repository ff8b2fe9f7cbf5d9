#!/usr/bin/python3
"""The regression test: reruns the reference cases (cases.py) with GRANFLOW
in a temporary directory and compares them with the stored reference set.
Prints every quantity checked; for one that moved, the stored value, the new
value and the absolute and relative change. Exits 1 if anything moved.

  check.py GRANFLOW [REFERENCE_DIR] [--keep DIR]   (DIR: new or empty)
"""
import argparse
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402
import compare  # noqa: E402
import extract  # noqa: E402
import store  # noqa: E402
from regenerate import DEFAULT_OUT  # noqa: E402


def check(granflow, reference_dir, work):
    stored = {n: store.read_case(reference_dir, n) for n, (kind, _) in cases.CASES.items() if kind != "input"}
    t0 = time.monotonic()
    cases.run_all(granflow, work)
    who = extract.provenance(os.path.join(work, "md_3d.h5"))
    ref_who = stored["md_3d"]["made_by"]
    print(f"granflow {who['code_version']}, pair kernel {who['pair_kernel']}, {who['compiler']}; "
          f"reference made by {ref_who['code_version']}, pair kernel {ref_who['pair_kernel']}, "
          f"{ref_who['compiler']}")
    report = compare.Report()
    for name, rec in stored.items():
        if rec.get("command") != cases.command_text(name):
            report.moved_(f"{name}.command", f"stored '{rec.get('command')}', now '{cases.command_text(name)}' "
                          "(cases.py changed: regenerate the reference)")
            continue
        new = extract.quantities(cases.CASES[name][0], work, name)
        quantities = {k: v for k, v in rec.items() if k in ("final_state", "series", "steps", "events", "summary")}
        compare.compare_case(report, name, quantities, new, who["pair_kernel"])
    print("\n".join(report.lines))
    took = time.monotonic() - t0
    if report.moved:
        print(f"regression: {report.moved} of {report.checks} quantities MOVED ({took:.1f} s).")
        print(f"If the change of physics is intended, regenerate the reference: {store.REGENERATE} "
              "(tests/data/README.md), and commit tests/data/reference with the change.")
        return 1
    print(f"regression: all {report.checks} quantities within tolerance ({took:.1f} s)")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("granflow")
    ap.add_argument("reference_dir", nargs="?", default=DEFAULT_OUT)
    ap.add_argument("--keep", metavar="DIR", help="run in DIR and keep the outputs")
    a = ap.parse_args()
    if not os.access(a.granflow, os.X_OK):
        sys.exit(f"regression: granflow binary '{a.granflow}' is not executable")
    granflow = os.path.abspath(a.granflow)
    try:
        if a.keep:
            if os.path.isdir(a.keep) and os.listdir(a.keep):
                print(f"regression: --keep directory '{a.keep}' is not empty (granflow refuses existing outputs)")
                return 1
            return check(granflow, a.reference_dir, a.keep)
        with tempfile.TemporaryDirectory(prefix="granflow_regression_") as tmp:
            return check(granflow, a.reference_dir, tmp)
    except (cases.RunError, FileNotFoundError) as e:
        print(f"regression: {e}")
        return 1


if __name__ == "__main__":
    sys.exit(main())
