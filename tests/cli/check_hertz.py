#!/usr/bin/env python3
"""Checks of tests/cli/test_hertz.sh on a run file.

law FILE NAME: the stored config says contact.law = NAME, and the potential
energy of the last frame, recomputed here from its positions, radii, box and
Lees-Edwards offset by brute force over all pairs, is that law's:
  linear: sum k zeta^2 / 2,   hertz: sum (2/5) k sqrt(R_eff) zeta^(5/2),
(k = contact.stiffness), to 1e-9 relative, while the other law's differs by
more than 1%.
"""
import re
import sys

import h5py
import numpy as np


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def energies(f):
    pos = f["/particles/all/position/value"][-1]
    radius = f["/particles/all/radius"][()]
    edges = f["/particles/all/box/edges/value"][-1]
    offset = float(f["/observables/lees_edwards_offset/value"][-1])
    d = pos.shape[1]
    L = float(edges[0][0])
    i, j = np.triu_indices(len(pos), 1)
    dr = pos[i] - pos[j]
    ny = np.round(dr[:, 1] / L)
    dr[:, 1] -= ny * L
    dr[:, 0] -= ny * offset
    dr[:, 0] -= np.round(dr[:, 0] / L) * L
    if d == 3:
        dr[:, 2] -= np.round(dr[:, 2] / L) * L
    zeta = radius[i] + radius[j] - np.sqrt((dr * dr).sum(axis=1))
    touch = zeta > 0
    z, ri, rj = zeta[touch], radius[i][touch], radius[j][touch]
    reff = ri * rj / (ri + rj)
    return {"linear": 0.5 * (z * z).sum(), "hertz": 0.4 * (np.sqrt(reff) * z ** 2.5).sum()}, int(touch.sum())


def law(path, name):
    with h5py.File(path, "r") as f:
        config = text(f["/granflow/provenance/config"][()])
        m = re.search(r'^\s*law\s*=\s*"([a-z]+)"', config, re.M)
        if not m or m.group(1) != name:
            sys.exit(f"{path}: stored contact.law is {m.group(1) if m else 'missing'}, expected {name}")
        k = float(re.search(r"^\s*stiffness\s*=\s*([0-9.eE+-]+)", config, re.M).group(1))
        stored = float(f["/observables/potential_energy/value"][-1])
        u, contacts = energies(f)
    if contacts < len(u):
        sys.exit(f"{path}: only {contacts} contacts in the last frame")
    mine, other = k * u[name], k * u["hertz" if name == "linear" else "linear"]
    if not abs(stored - mine) <= 1e-9 * abs(mine):
        sys.exit(f"{path}: stored U = {stored!r}, the {name} law gives {mine!r}")
    if not abs(stored - other) > 1e-2 * abs(stored):
        sys.exit(f"{path}: stored U = {stored!r} is also the other law's {other!r}: the check cannot tell them apart")
    print(f"{path}: U = {stored:.10g} ({name}; the other law would give {other:.6g}), {contacts} contacts")


if __name__ == "__main__":
    if sys.argv[1] == "law":
        law(sys.argv[2], sys.argv[3])
    else:
        sys.exit(f"unknown check {sys.argv[1]}")
