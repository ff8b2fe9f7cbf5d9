#!/usr/bin/python3
"""The comparator on the stored reference itself, without granflow: the
reference against an exact copy passes; each kind of change (a series value,
a position, the hash, an event, a summary number, a key) is reported as
moved with its stored and new value; changes within the tolerances and a
position wrapped into another image are not.

  test_compare.py [REFERENCE_DIR]
"""
import copy
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cases  # noqa: E402
import compare  # noqa: E402
import store  # noqa: E402
from regenerate import DEFAULT_OUT  # noqa: E402

failures = []
PARTS = ("final_state", "series", "steps", "events", "summary")


def as_new(record):
    """The record's quantities as extract.quantities would return them."""
    new = copy.deepcopy({k: v for k, v in record.items() if k in PARTS})
    if "final_state" in new:
        hashes = new["final_state"]["sha256"]
        new["final_state"]["sha256"] = hashes[record["made_by"]["pair_kernel"]]
    return new


def run(stored, new, kernel):
    report = compare.Report()
    for name in stored:
        quantities = {k: v for k, v in stored[name].items() if k in PARTS}
        compare.compare_case(report, name, quantities, new[name], kernel)
    return report


def expect(label, change, moved, must_contain=()):
    stored = {n: store.read_case(REF, n) for n, (kind, _) in cases.CASES.items() if kind != "input"}
    kernel = stored["md_3d"]["made_by"]["pair_kernel"]
    new = {n: as_new(r) for n, r in stored.items()}
    kernel = change(new) or kernel
    report = run(stored, new, kernel)
    text = "\n".join(report.lines)
    if report.moved != moved:
        failures.append(f"{label}: expected {moved} moved, got {report.moved}:\n" +
                        "\n".join(line for line in report.lines if not line.startswith("ok")))
    for s in must_contain:
        if s not in text:
            failures.append(f"{label}: the report does not contain '{s}'")


def scale(path, factor):
    def change(new):
        case, part, key, i = path
        new[case][part][key][i] *= factor
    return change


def shift_position(dx):
    def change(new):
        new["md_3d"]["final_state"]["positions"][7][0] += dx
    return change


def main():
    global REF
    REF = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_OUT
    tol = compare.RELATIVE_TOLERANCE
    box = store.read_case(REF, "md_3d")["final_state"]["box_edges"][0][0]
    expect("identical", lambda new: None, 0)
    expect("series value", scale(("md_3d", "series", "pressure", 40), 1 + 100 * tol), 1,
           ["MOVED  md_3d.series.pressure[40]: stored", "rel 0.0001", "1 of 100 values moved"])
    expect("series within tolerance", scale(("md_3d", "series", "pressure", 40), 1 + tol / 100), 0)
    expect("aqs event energy", scale(("aqs_3d", "events", "energy_drop", 0), 1 + 100 * tol), 1,
           ["aqs_3d.events.energy_drop[0]"])
    expect("position", shift_position(10 * compare.POSITION_TOLERANCE), 1,
           ["MOVED  md_3d.final_state.positions[7]", "1 of 256 particles moved"])
    expect("position in another image", shift_position(box), 0)

    def hash_changed(new):
        new["md_2d"]["final_state"]["sha256"] = "0" * 64
    expect("hash", hash_changed, 1, ["MOVED  md_2d.final_state.sha256"])
    expect("other kernel path: hashes not compared", lambda new: "no-such-kernel", 0,
           ["no stored hash for kernel path no-such-kernel"])

    def event_lost(new):
        for col in new["aqs_3d"]["events"].values():
            col.pop()
    stored_events = store.read_case(REF, "aqs_3d")["events"]
    expect("an event fewer", event_lost, len(stored_events),
           [f"MOVED  aqs_3d.events.energy_drop: stored {len(stored_events['step'])} values ["])

    def fssa_tau(new):
        new["fssa_md"]["summary"]["tau"] *= 1 + 100 * tol
    expect("fssa tau", fssa_tau, 1, ["MOVED  fssa_md.summary.tau: stored"])

    def fssa_events(new):
        new["fssa_md"]["summary"]["events_per_size"][1]["events"] += 1
    expect("fssa event count", fssa_events, 1, ["fssa_md.summary.events_per_size[1].events"])

    def analyze_key(new):
        del new["analyze_md_3d"]["summary"]["xi_s"]
        new["analyze_md_3d"]["summary"]["xi_new"] = 1.0
    expect("analyze keys", analyze_key, 2, ["xi_s: stored", "xi_new: new key"])
    for f in failures:
        print("FAIL: " + f)
    print(f"test_compare: {'FAILED' if failures else 'passed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
