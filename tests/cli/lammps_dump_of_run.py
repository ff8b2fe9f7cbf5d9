#!/usr/bin/env python3
"""A granflow md run file's frames as a LAMMPS text dump, for the round trip
of `granflow import lammps` (tests/cli/test_import.sh).

    lammps_dump_of_run.py RUN.h5 DUMP SERIES LOG RATE

writes what LAMMPS's `dump custom ... id type x y [z] vx vy [vz] radius`
with `dump_modify format float %.17g` would (Python's repr, the shortest
string that reads back to the same double): a triclinic box whose tilt xy is
the frame's Lees-Edwards offset (LAMMPS's bounding box: xlo_bound =
min(0, xy), xhi_bound = L + max(0, xy)), atoms in a shuffled order with ids
tag + 1, lab-frame velocities du + gammadot y e_x (gammadot = RATE, per code
time), a fix print series (step, potential energy) of /granflow/series and
a thermo log of it in LAMMPS's layout (version line, "Step Time PotEng Pxy
Xy Ly" with Pxy = -shear_stress and Xy the strain times L folded into
[-L/2, L/2) as LAMMPS's flip keeps it), split into two runs that share
their boundary row.
"""
import random
import sys

import h5py
import numpy as np

run, dump, series, log, rate = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], float(sys.argv[5])
f = h5py.File(run, "r")
L = float(f["granflow"].attrs["box_length"])
d = int(f["particles/all/box"].attrs["dimension"])
pos = f["particles/all/position/value"]
vel = f["particles/all/velocity/value"]
step = f["particles/all/position/step"][()]
offset = f["observables/lees_edwards_offset/value"][()]
radius = f["particles/all/radius"][()]
species = f["particles/all/species"][()]
n = radius.size
order = list(range(n))
random.Random(5).shuffle(order)
axes = "xyz"[:d]
with open(dump, "w") as out:
    for k in range(pos.shape[0]):
        r = pos[k]
        u = np.array(vel[k])
        u[:, 0] += rate * r[:, 1]  # lab frame
        xy = float(offset[k])
        out.write(f"ITEM: TIMESTEP\n{int(step[k])}\nITEM: NUMBER OF ATOMS\n{n}\n")
        out.write("ITEM: BOX BOUNDS xy xz yz pp pp pp\n")
        out.write(f"{min(0.0, xy)!r} {L + max(0.0, xy)!r} {xy!r}\n")
        out.write(f"0 {L!r} 0\n")
        out.write(f"0 {L!r} 0\n" if d == 3 else "-0.5 0.5 0\n")
        out.write("ITEM: ATOMS id type " + " ".join(axes) + " " + " ".join("v" + a for a in axes) + " radius\n")
        for i in order:
            vals = [repr(float(x)) for x in r[i]] + [repr(float(x)) for x in u[i]]
            out.write(f"{i + 1} {int(species[i]) + 1} {' '.join(vals)} {float(radius[i])!r}\n")
with open(series, "w") as out:
    out.write("# Fix print output for fix series\n")
    for s, e in zip(f["granflow/series/step"][()], f["granflow/series/potential_energy"][()]):
        out.write(f"{int(s)} {float(e)!r}\n")
g = f["granflow/series"]
steps, energy = g["step"][()], g["potential_energy"][()]
stress, strain, time = g["shear_stress"][()], g["strain"][()], g["time"][()]
half = len(steps) // 2
with open(log, "w") as out:
    out.write("LAMMPS (granflow test, written from a run file)\n")
    out.write(f"units lj\ndimension {d}\nthermo_modify norm no\n")
    for rows in (range(0, half + 1), range(half, len(steps))):
        out.write("run 100\nStep Time PotEng Pxy Xy Ly\n")
        for i in rows:
            xy = strain[i] * L
            xy -= L * np.floor(xy / L + 0.5)
            out.write(f"{int(steps[i])} {float(time[i])!r} {float(energy[i])!r} {-float(stress[i])!r} {float(xy)!r} {L!r}\n")
        out.write("Loop time of 0.1 on 1 procs for 100 steps with 512 atoms\n\n")
