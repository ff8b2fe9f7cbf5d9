#!/usr/bin/env python3
"""Steady shear stress and pressure of a granflow run file against a LAMMPS
series of in.shear_hertz.lmp (columns step, strain, P_xy, pressure), for
bench/run_hertz_vs_lammps.sh.

Each series is cut to strain > STEADY and split into BLOCKS contiguous
blocks of equal length; the mean is the mean of the block means and its
standard error their standard deviation / sqrt(BLOCKS). The shear stress is
sigma = -(P_xy + P_yx) / 2 (granflow's shear_stress; LAMMPS's -pxy). The
difference of the two means is given in units of the combined standard
error sqrt(se_1^2 + se_2^2); |z| < 3 is the agreement asked for. Exit 0
either way (the table says which).
usage: hertz_compare.py GRANFLOW.h5 LAMMPS_SERIES.txt STEADY BLOCKS [LAW=hertz]
"""
import sys

import h5py
import numpy as np


def block_mean(x, blocks):
    m = len(x) // blocks
    if m < 2:
        raise SystemExit(f"only {len(x)} samples in the steady state: too few for {blocks} blocks")
    b = x[: m * blocks].reshape(blocks, m).mean(axis=1)
    return b.mean(), b.std(ddof=1) / np.sqrt(blocks), len(x)


def main():
    gf_file, lmp_file, steady, blocks = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
    name = sys.argv[5] if len(sys.argv) > 5 else "hertz"
    with h5py.File(gf_file, "r") as f:
        strain = f["/granflow/series/strain"][()]
        sigma = f["/granflow/series/shear_stress"][()]
        press = f["/granflow/series/pressure"][()]
        law = f["/granflow/provenance/config"][()]
        law = law.decode() if isinstance(law, bytes) else str(law)
        if f'law = "{name}"' not in law:
            raise SystemExit(f"{gf_file}: the stored config does not say contact.law = \"{name}\"")
    lmp = np.loadtxt(lmp_file, comments="#")
    keep_g, keep_l = strain > steady, lmp[:, 1] > steady
    rows = [("shear stress sigma", sigma[keep_g], -lmp[keep_l, 2]), ("pressure p", press[keep_g], lmp[keep_l, 3])]
    print("| quantity | granflow mean | se | LAMMPS mean | se | difference / combined se | within 3 se |")
    print("|---|---|---|---|---|---|---|")
    for name, g, l in rows:
        gm, gs, gn = block_mean(g, blocks)
        lm, ls, ln = block_mean(l, blocks)
        z = (gm - lm) / np.hypot(gs, ls)
        print(f"| {name} | {gm:.5g} | {gs:.2g} | {lm:.5g} | {ls:.2g} | {z:+.2f} | {'yes' if abs(z) < 3 else 'NO'} |")
    print(f"\nsamples in the steady state: granflow {gn}, LAMMPS {ln}")


main()
