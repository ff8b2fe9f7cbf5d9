#!/usr/bin/env python3
"""Writes harmonic.table for pair_harmonic.lmp: the one-sided harmonic
contact E(r) = k_s (c - r)^2 / 2, F(r) = -dE/dr = k_s (c - r) for r < c,
with c = R_i + R_j (1.0, 1.2 and 1.4 for the small-small, small-large and
large-large pairs of granflow's default mixture, k_s = 1).

Each section runs from r = c/2 (an overlap no run reaches) to r = c and gives
LAMMPS the exact end slopes of F (FPRIME), so its clamped cubic splines of E
(degree 2) and F (degree 1) are exact, not approximations of the law.
usage: harmonic_table.py [OUT (harmonic.table)] [POINTS (1001)]
"""
import sys

K_S = 1.0
PAIRS = (("small_small", 1.0), ("small_large", 1.2), ("large_large", 1.4))


def section(name, contact, points):
    lines = [name, f"N {points} R {contact / 2!r} {contact!r} FPRIME {-K_S!r} {-K_S!r}", ""]
    for i in range(points):
        r = contact if i == points - 1 else contact / 2 + (contact / 2) * i / (points - 1)
        overlap = contact - r
        lines.append(f"{i + 1} {r!r} {0.5 * K_S * overlap * overlap!r} {K_S * overlap!r}")
    return lines + [""]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "harmonic.table"
    points = int(sys.argv[2]) if len(sys.argv) > 2 else 1001
    text = ["# granflow: one-sided harmonic contact E = k_s (c - r)^2 / 2, k_s = 1 (bench/lammps/harmonic_table.py)", ""]
    for name, contact in PAIRS:
        text += section(name, contact, points)
    with open(out, "w") as fh:
        fh.write("\n".join(text) + "\n")


if __name__ == "__main__":
    main()
