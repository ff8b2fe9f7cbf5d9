#!/usr/bin/python3
"""granflow report: reads granflow outputs (md/aqs run files, analyze and fssa
outputs) and writes OUTPUT/index.html with PNG figures beside it.

Normally run by `granflow report`, which checks and classifies the inputs:
    report.py --output DIR [--overwrite] [--quiet] --input KIND PATH [--input KIND PATH ...]
with KIND one of md, aqs, analysis, fssa. Errors are one line on stderr:
exit 3 for a bad input, 1 otherwise."""
import argparse
import os
import shutil
import signal
import sys
import tempfile
import traceback

sys.dont_write_bytecode = True  # nothing written into the source tree

PREFIX = "granflow report"


def die(message, code):
    print(f"{PREFIX}: {message}", file=sys.stderr)
    sys.exit(code)


def check_modules():
    missing = []
    for m in ("numpy", "h5py", "matplotlib"):
        try:
            __import__(m)
        except ImportError:
            missing.append(m)
    if missing:
        die(f"{sys.executable} has no {', '.join(missing)}: install python3-matplotlib python3-h5py "
            "(or point GRANFLOW_PYTHON at a python that has them)", 1)


def parse(argv):
    p = argparse.ArgumentParser(prog="report.py", description=__doc__)
    p.add_argument("--output", required=True)
    p.add_argument("--overwrite", action="store_true")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--input", nargs=2, action="append", metavar=("KIND", "PATH"), required=True)
    return p.parse_args(argv)


def build(args):
    import gfinputs

    try:
        runs, analyses, fssas = gfinputs.read_inputs([tuple(x) for x in args.input])
    except gfinputs.InputError as e:
        die(f"file error: {e}", 3)
    index = os.path.join(args.output, "index.html")
    if os.path.exists(index) and not args.overwrite:
        die(f"file error: '{index}' exists; pass --overwrite to replace the report", 3)
    # Everything is drawn into a staging folder beside the output and moved
    # into it only when every figure was drawn: a failure or an interrupt
    # leaves the output as it was.
    parent = os.path.dirname(os.path.abspath(args.output))
    try:
        os.makedirs(parent, exist_ok=True)
        staging = tempfile.mkdtemp(prefix=f".{os.path.basename(os.path.abspath(args.output))}.staging-", dir=parent)
    except OSError as e:
        die(f"file error: cannot create '{args.output}': {e.strerror}", 3)
    try:
        return _build_into(args, staging, runs, analyses, fssas)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _inputs_of(args):
    """The paths among a figure's arguments (lists of run, analysis or fssa records)."""
    paths = []
    for a in args:
        for item in a if isinstance(a, list) else []:
            if hasattr(item, "path"):
                paths.append(item.path)
    return paths


def _publish(staging, output):
    """Moves the staged files into output, the page last; fsyncs them and the folder."""
    os.makedirs(output, exist_ok=True)
    names = sorted(n for n in os.listdir(staging) if n != "index.html") + ["index.html"]
    for name in names:
        with open(os.path.join(staging, name), "rb") as f:
            os.fsync(f.fileno())
        os.replace(os.path.join(staging, name), os.path.join(output, name))
    fd = os.open(output, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _build_into(args, out, runs, analyses, fssas):
    import figure as fg
    import figures_analysis as fa
    import figures_events as fe
    import figures_runs as fr
    import page

    failures = []

    def make(fn, *a):
        try:
            return fn(*a, out)
        except Exception as e:  # a figure that fails is reported by name and inputs, the others are still tried
            import matplotlib.pyplot as plt
            plt.close("all")
            where = traceback.extract_tb(e.__traceback__)[-1]
            msg = f"{type(e).__name__}: {e} ({os.path.basename(where.filename)}:{where.lineno})"
            inputs = _inputs_of(a)
            shown = ", ".join(f"'{p}'" for p in inputs[:4]) + (f" and {len(inputs) - 4} more" if len(inputs) > 4 else "")
            failures.append(f"{fn.__name__} from {shown or 'no inputs'}: {msg}")
            return fg.missing(fn.__name__, fn.__name__.replace("_", " "), f"failed while drawing: {msg}")

    sections = [
        fg.Section("Velocity and vorticity statistics", [make(fa.pdfs, analyses, "du"), make(fa.pdfs, analyses, "omega")]),
        fg.Section("Correlations", [make(fa.correlation, analyses), make(fa.xi_s_against_phi, analyses)]),
        fg.Section("Energy spectrum", [make(fa.spectrum, analyses, fssas)]),
        fg.Section("Avalanches: energy drops", [make(fe.raw_ccdfs, fssas), make(fe.collapsed_ccdfs, fssas),
                                                make(fe.threshold_scan, fssas)]),
        fg.Section("Vortex clusters", [make(fa.clusters, analyses), make(fa.xi_c_against_phi, analyses),
                                       make(fa.psi, analyses)]),
        fg.Section("Flow curves", [make(fr.flow_rate, runs), make(fr.flow_phi, runs)]),
        fg.Section("MD against AQS", [make(fr.stress_strain, runs), make(fr.spectra, analyses),
                                      make(fr.ccdfs, fssas)]),
    ]
    rows = fa.fits(analyses) + fe.fits(fssas) + fr.fits(runs)
    notes = fr.notes(runs) + [f"figure failed: {f}" for f in failures]
    for f in fssas:
        for route, r in f.routes.items():
            if r["attrs"].get("fit_status", "ok") != "ok":
                notes.append(f"'{f.path}' ({route}): no FSSA fit: {r['attrs'].get('fit_status')}")
    import answer
    _, made, missing = page.write(out, sections, rows, notes, runs, analyses, fssas,
                                  (answer.rows(analyses, fssas), answer.HEADER))
    if failures:
        for f in failures:
            print(f"{PREFIX}: figure failed: {f}", file=sys.stderr)
        print(f"{PREFIX}: nothing written to '{args.output}'", file=sys.stderr)
        return 1
    _publish(out, args.output)
    path = os.path.join(args.output, "index.html")
    if not args.quiet:
        print(f"wrote '{path}': {made} figures, {missing} not available (reasons on the page), {len(rows)} fitted "
              "numbers")
    return 0


def main(argv):
    # SIGTERM unwinds like SIGINT, so the staging folder is removed.
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    check_modules()
    args = parse(argv)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    try:
        return build(args)
    except SystemExit:
        raise
    except Exception as e:
        where = traceback.extract_tb(e.__traceback__)[-1]
        die(f"error: {type(e).__name__}: {e} ({os.path.basename(where.filename)}:{where.lineno})", 1)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
