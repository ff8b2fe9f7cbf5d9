"""Stored reference against new results: what moved, and by how much.

Every check yields one line: "ok" or "MOVED", the quantity, and for a move
the stored value, the new value, the absolute and the relative change of the
worst element, and how many elements moved. Tolerances and why are in
tests/data/README.md; in short:

- final state, same pair-kernel path as the stored hash: SHA-256 bitwise.
- final positions, any path: minimum-image distance per particle at most
  POSITION_TOLERANCE (length units of the run file, 2 R_S).
- series, AQS tables and events, analyze and fssa numbers: relative change at
  most RELATIVE_TOLERANCE; integers (steps, counts) exactly; strings exactly.
"""
import math

import numpy as np

# Measured drift between kernel paths and the growth of a one-ulp
# perturbation over these runs: see tests/data/README.md.
# A one-ulp change of every x coordinate of the start moves the final
# positions by at most 2.1e-10 and the series, events and per-step tables by
# at most 1.5e-8 relative: margins of about 500 and 70.
POSITION_TOLERANCE = 1e-7
RELATIVE_TOLERANCE = 1e-6
# A relative change is taken against max(|stored|, FLOOR * max |stored| of
# the column): values near zero in a column (a shear stress crossing zero)
# are judged on the column's scale instead of blowing up.
FLOOR = 1e-3


class Report:
    def __init__(self):
        self.lines = []
        self.moved = 0
        self.checks = 0

    def ok(self, what, detail=""):
        self.checks += 1
        self.lines.append(f"ok     {what}" + (f" ({detail})" if detail else ""))

    def moved_(self, what, detail):
        self.checks += 1
        self.moved += 1
        self.lines.append(f"MOVED  {what}: {detail}")

    def note(self, what):
        self.lines.append(f"note   {what}")


def _is_int(values):
    return all(isinstance(v, int) and not isinstance(v, bool) for v in values)


def _fmt(x):
    return f"{x:.17g}" if isinstance(x, float) else str(x)


def _short(values, first=6):
    shown = ", ".join(f"{v:.6g}" if isinstance(v, float) else str(v) for v in values[:first])
    return "[" + shown + (", ..." if len(values) > first else "") + "]"


def compare_column(report, what, stored, new, rtol=RELATIVE_TOLERANCE):
    """A list of numbers (or one number): integers exactly, floats to rtol."""
    scalar = not isinstance(stored, list)
    s_list, n_list = ([stored], [new]) if scalar else (stored, new)
    if not isinstance(n_list, list) or len(s_list) != len(n_list):
        got = f"{len(n_list)} values {_short(n_list)}" if isinstance(n_list, list) else repr(new)
        report.moved_(what, f"stored {len(s_list)} values {_short(s_list)}, new {got}")
        return
    if not s_list:
        report.ok(what, "empty")
        return
    exact = _is_int(s_list)
    s = np.asarray(s_list, dtype=float)
    n = np.asarray(n_list, dtype=float)
    both_nan = np.isnan(s) & np.isnan(n)
    diff = np.where(both_nan, 0.0, np.abs(n - s))
    diff = np.where(np.isnan(diff), np.inf, diff)
    finite = np.abs(s[np.isfinite(s)])
    scale = FLOOR * (finite.max() if finite.size else 0.0)
    denom = np.maximum(np.abs(s), scale)
    rel = np.where(diff == 0, 0.0, diff / np.where(denom > 0, denom, 1.0))
    bad = diff > 0 if exact else rel > rtol
    worst = int(np.argmax(rel))
    where = "" if scalar else f"[{worst}]"
    kind = "exact" if exact else f"rtol {rtol:g}"
    if bad.any():
        count = "" if scalar else f"; {int(bad.sum())} of {len(s_list)} values moved"
        report.moved_(what + where, f"stored {_fmt(s_list[worst])}, new {_fmt(n_list[worst])}, "
                      f"abs {diff[worst]:.3g}, rel {rel[worst]:.3g} ({kind}){count}")
    else:
        values = "" if scalar else f"{len(s_list)} values, "
        report.ok(what, f"{values}max rel {rel.max():.2g}, {kind}")


def compare_table(report, what, stored, new, rtol=RELATIVE_TOLERANCE):
    for key in stored:
        if key not in new:
            report.moved_(f"{what}.{key}", "missing in the new output")
        else:
            compare_column(report, f"{what}.{key}", stored[key], new[key], rtol)


def compare_value(report, what, stored, new, rtol=RELATIVE_TOLERANCE):
    """Summary JSON values: dicts by key, lists by element, numbers to rtol."""
    if isinstance(stored, dict) and isinstance(new, dict):
        for key in sorted(set(stored) | set(new)):
            if key not in new:
                report.moved_(f"{what}.{key}", f"stored {stored[key]!r}, missing in the new output")
            elif key not in stored:
                report.moved_(f"{what}.{key}", f"new key with value {new[key]!r}, not in the reference")
            else:
                compare_value(report, f"{what}.{key}", stored[key], new[key], rtol)
    elif isinstance(stored, list) and isinstance(new, list) and any(isinstance(v, (dict, list)) for v in stored):
        if len(stored) != len(new):
            report.moved_(what, f"stored {len(stored)} entries, new {len(new)}")
            return
        for i, (s, n) in enumerate(zip(stored, new)):
            compare_value(report, f"{what}[{i}]", s, n, rtol)
    elif _number_like(stored) and _number_like(new):
        compare_column(report, what, stored, new, rtol)
    elif stored == new:
        report.ok(what, "equal")
    else:
        report.moved_(what, f"stored {stored!r}, new {new!r}")


def _number_like(v):
    if isinstance(v, list):
        return all(_number_like(x) for x in v)
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def min_image_distances(stored_pos, new_pos, edges):
    """Per-particle distance between two wrapped configurations in the
    sheared cell whose lattice vectors are the rows of `edges`."""
    E = np.asarray(edges, dtype=float)
    d = np.asarray(new_pos, dtype=float) - np.asarray(stored_pos, dtype=float)
    frac = np.linalg.solve(E.T, d.T).T
    frac -= np.round(frac)
    return np.linalg.norm(frac @ E, axis=1)


def compare_final_state(report, what, stored, new, kernel, tolerance=POSITION_TOLERANCE):
    hashes = stored["sha256"]
    if kernel in hashes:
        if hashes[kernel] == new["sha256"]:
            report.ok(f"{what}.sha256", f"bitwise equal, kernel path {kernel}")
        else:
            report.moved_(f"{what}.sha256", f"stored {hashes[kernel]}, new {new['sha256']} (kernel path {kernel}: "
                          "the final state is no longer the same bits)")
    else:
        report.note(f"{what}.sha256: no stored hash for kernel path {kernel} (stored: {', '.join(sorted(hashes))}); "
                    f"positions are checked within {tolerance:g}")
    compare_column(report, f"{what}.step", stored["step"], new["step"])
    compare_column(report, f"{what}.strain", stored["strain"], new["strain"])
    if len(stored["positions"]) != len(new["positions"]):
        report.moved_(f"{what}.positions", f"stored {len(stored['positions'])} particles, new {len(new['positions'])}")
        return
    dist = min_image_distances(stored["positions"], new["positions"], new["box_edges"])
    worst = int(np.argmax(dist))
    if dist[worst] > tolerance or not math.isfinite(dist[worst]):
        report.moved_(f"{what}.positions[{worst}]",
                      f"stored {stored['positions'][worst]}, new {new['positions'][worst]}, "
                      f"distance {dist[worst]:.3g} (tolerance {tolerance:g}); "
                      f"{int((dist > tolerance).sum())} of {len(dist)} particles moved")
    else:
        report.ok(f"{what}.positions", f"{len(dist)} particles, max distance {dist[worst]:.2g}, "
                  f"tolerance {tolerance:g}")


def compare_case(report, name, stored, new, kernel):
    """One case's stored quantities against the new ones."""
    for part, value in stored.items():
        what = f"{name}.{part}"
        if part not in new:
            report.moved_(what, "not produced by the new run")
        elif part == "final_state":
            compare_final_state(report, what, value, new[part], kernel)
        elif part == "summary":
            compare_value(report, what, value, new[part])
        else:
            compare_table(report, what, value, new[part])
