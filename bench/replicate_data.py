#!/usr/bin/env python3
"""Replicates a LAMMPS data file (atom_style sphere, xy tilt) n x n x n times
(n x n for a 2D state, dim = 2: z is kept).

The images of the sheared cell are r + a*A1 + b*A2 + c*A3 with A1 = (L,0,0),
A2 = (xy,L,0), A3 = (0,0,L); the new cell has side n*L and tilt n*xy, so the
Lees-Edwards strain xy/L is unchanged. Used by the benchmark to make the
N = 65536 state from the shared N = 8192 one (both engines read the result).
usage: replicate_data.py IN.data OUT.data [n=2] [dim=3]
"""
import sys


def read(path):
    lines = open(path).read().splitlines()
    box, atoms, vels, section = {}, [], [], None
    for line in lines[1:]:
        text = line.split("#")[0].strip()
        if not text:
            continue
        words = text.split()
        if words[0] in ("Atoms", "Velocities", "Masses"):
            section = words[0]
            continue
        if section is None:
            if "xlo" in words: box["x"] = (float(words[0]), float(words[1]))
            elif "ylo" in words: box["y"] = (float(words[0]), float(words[1]))
            elif "zlo" in words: box["z"] = (float(words[0]), float(words[1]))
            elif "xy" in words: box["xy"] = float(words[0])
        elif section == "Atoms":
            atoms.append(words)
        elif section == "Velocities":
            vels.append(words)
    return box, atoms, {v[0]: v[1:4] for v in vels}


def main():
    src, dst = sys.argv[1], sys.argv[2]
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 2
    dim = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    nz = n if dim == 3 else 1
    box, atoms, vels = read(src)
    L = box["x"][1] - box["x"][0]
    xy = box.get("xy", 0.0)
    out = [f"LAMMPS data file: {src} replicated {n}x{n}x{nz}", "",
           f"{len(atoms) * n * n * nz} atoms", "2 atom types", "",
           f"{box['x'][0]} {box['x'][0] + n * L} xlo xhi",
           f"{box['y'][0]} {box['y'][0] + n * L} ylo yhi",
           f"{box['z'][0]} {box['z'][0] + nz * (box['z'][1] - box['z'][0])} zlo zhi",
           f"{n * xy} 0 0 xy xz yz", "", "Atoms # sphere", ""]
    vout = ["", "Velocities", ""]
    new_id = 0
    for a in range(n):
        for b in range(n):
            for c in range(nz):
                for w in atoms:
                    new_id += 1
                    x = float(w[4]) + a * L + b * xy
                    y = float(w[5]) + b * L
                    z = float(w[6]) + c * L
                    out.append(f"{new_id} {w[1]} {w[2]} {w[3]} {x!r} {y!r} {z!r}")
                    v = vels.get(w[0], ["0", "0", "0"])
                    vout.append(f"{new_id} {v[0]} {v[1]} {v[2]} 0 0 0")
    open(dst, "w").write("\n".join(out + vout) + "\n")


if __name__ == "__main__":
    main()
