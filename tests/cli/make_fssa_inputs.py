"""Small fake-but-valid inputs for the fssa CLI test (tests/cli/test_fssa.sh).

  md   OUT.h5 --box L --seed S [--dim D] [--events N] [--large-radius R]   an MD run file laid out
       as src/io/run_file.cpp writes it; U(t) is a ramp (0.01 per sample)
       with a one-sample drop every 3rd sample whose sizes follow
       P(S) ~ S^-tau f(S/L^d_f); the ramp steps are the median |dU| (0.01)
  aqs  OUT.h5 --box L --seed S [--dim D] [--events N]   a run file with the
       AQS events group /granflow/events (the AQS driver's schema)
  analysis OUT.h5 --exponent X [--stderr E] [--mode M] [--mean-diameter D]  an analyze output
  truth FILE.h5   prints the events the test expects fssa to count (strain > 1)

Drop sizes: tau = 1.3, d_f = 1.5, f(x) = (1 + x/(tau-1)) exp(-x), S >= 1 in
code units, the law tests/avalanche/synthetic.hpp uses.
"""
import argparse
import sys

import h5py
import numpy as np

TAU, D_F = 1.3, 1.5
VLEN = h5py.string_dtype("utf-8")


def draw_sizes(n, box, rng):
    a = 1.0 / (TAU - 1.0)
    f_max = a * np.exp(-(1.0 - 1.0 / a))
    cutoff = box ** D_F
    out = np.empty(0)
    while out.size < n:
        s = (1.0 - rng.random(4 * n)) ** (-1.0 / (TAU - 1.0))
        f = (1.0 + s / cutoff * a) * np.exp(-s / cutoff)
        out = np.concatenate([out, s[rng.random(s.size) * f_max <= f]])
    return out[:n]


def extendible(group, name, data, row=()):
    data = np.asarray(data)
    group.create_dataset(name, data=data, maxshape=(None,) + tuple(row), chunks=(64,) + tuple(row))


def frame_element(f, path, row):
    g = f.create_group(path)
    extendible(g, "value", np.zeros((0,) + row), row)
    extendible(g, "step", np.zeros(0, dtype="<i8"))
    extendible(g, "time", np.zeros(0))


def run_layout(path, mode, dim, box, large_radius, n_particles=8):
    """The layout of src/io/run_file.cpp (write_layout) with no frames."""
    f = h5py.File(path, "w")
    h5md = f.create_group("h5md")
    h5md.attrs["version"] = np.array([1, 1], dtype="<i4")
    f.create_group("h5md/author").attrs.create("name", "granflow test", dtype=VLEN)
    creator = f.create_group("h5md/creator")
    creator.attrs.create("name", "granflow", dtype=VLEN)
    creator.attrs.create("version", "test", dtype=VLEN)
    b = f.create_group("particles/all/box")
    b.attrs["dimension"] = np.int32(dim)
    b.attrs["boundary"] = np.array([b"periodic"] * dim, dtype="S8")
    f["particles/all/species"] = np.array([i % 2 for i in range(n_particles)], dtype="<i4")
    f["particles/all/radius"] = np.array([large_radius if i % 2 else 0.5 for i in range(n_particles)])
    frame_element(f, "particles/all/box/edges", (dim, dim))
    frame_element(f, "particles/all/position", (n_particles, dim))
    frame_element(f, "particles/all/velocity", (n_particles, dim))
    for name in ["strain", "lees_edwards_offset", "potential_energy", "kinetic_energy", "pressure",
                 "shear_stress", "coordination", "coordination_no_rattlers"]:
        frame_element(f, "observables/" + name, ())
    for name in ["pressure_tensor", "pressure_tensor_kinetic", "pressure_tensor_elastic", "pressure_tensor_damping"]:
        frame_element(f, "observables/" + name, (dim, dim))
    prov = f.create_group("granflow/provenance", track_order=True)
    prov.create_dataset("config", data="# fake run for the fssa test\n", dtype=VLEN)
    prov.attrs.create("mode", mode, dtype=VLEN)
    f["granflow"].attrs.create("format_version", "2.0", dtype=VLEN)  # io/format_version.hpp
    prov.attrs.create("hdf5_version", "test", dtype=VLEN)
    prov.attrs.create("code_version", "test", dtype=VLEN)
    f["granflow"].attrs["box_length"] = float(box)
    return f


def write_md(args):
    rng = np.random.default_rng(args.seed)
    sizes = draw_sizes(args.events, args.box, rng)
    # Sample i: ramp +0.01 except a one-sample drop every 3rd sample (so the
    # median |dU| is a ramp step, 0.01, before and after strain 1); strain
    # 1e-3 per sample from 0.5, so the first sixth or so is before steady state.
    n = 3 * args.events + 2
    u = np.empty(n)
    sigma = np.empty(n)
    u[0], sigma[0] = 100.0, 0.1
    for i in range(1, n):
        k = (i - 2) // 3
        drop = i >= 2 and (i - 2) % 3 == 0 and k < sizes.size
        u[i] = u[i - 1] - sizes[k] if drop else u[i - 1] + 0.01
        sigma[i] = sigma[i - 1] - (1e-3 * sizes[k] if drop else -1e-5)
    strain = 0.5 + 1e-3 * np.arange(n)
    f = run_layout(args.out, "md", args.dim, args.box, args.large_radius)
    s = f.create_group("granflow/series")
    extendible(s, "step", 10 * np.arange(n, dtype="<i8"))
    extendible(s, "time", 0.05 * np.arange(n))
    extendible(s, "strain", strain)
    extendible(s, "potential_energy", u)
    extendible(s, "kinetic_energy", np.full(n, 1e-3))
    extendible(s, "pressure", np.full(n, 0.04))
    extendible(s, "shear_stress", sigma)
    extendible(s, "coordination", np.full(n, 5.0))
    extendible(s, "coordination_no_rattlers", np.full(n, 5.2))
    extendible(s, "pressure_tensor", np.zeros((n, args.dim, args.dim)), (args.dim, args.dim))
    f.close()


def write_aqs(args):
    rng = np.random.default_rng(args.seed)
    n = args.events
    f = run_layout(args.out, "aqs", args.dim, args.box, args.large_radius)
    a = f.create_group("granflow/aqs")
    steps = 3 * n
    a["strain"] = 1e-3 * np.arange(steps) + 0.5
    a["potential_energy"] = np.full(steps, 1.0)
    a["shear_stress"] = np.full(steps, 0.01)
    a["pressure"] = np.full(steps, 0.04)
    e = f.create_group("granflow/events")
    step = np.sort(rng.choice(np.arange(1, steps), size=n, replace=False)).astype("<i8")
    e["step"] = step
    e["strain"] = 0.5 + 1e-3 * step
    e["energy_drop"] = draw_sizes(n, args.box, rng)
    e["stress_drop"] = 1e-3 * e["energy_drop"][()]
    e["moved_particles"] = rng.integers(1, 8, size=n).astype("<i8")
    e["participation_ratio"] = rng.random(n)
    e["radius_of_gyration"] = rng.random(n) * args.box
    f.close()


def write_analysis(args):
    with h5py.File(args.out, "w") as f:
        g = f.create_group("analysis/spectrum")
        g.attrs["exponent"] = args.exponent
        if args.mean_diameter is not None:
            f["analysis"].attrs["mean_diameter"] = args.mean_diameter
        if args.stderr is not None:
            g.attrs["exponent_stderr"] = args.stderr
        # As `granflow analyze` writes it: its own mode, and its inputs' drivers
        # (a fixed-length string array, comma-separated here) as the route.
        prov = f.create_group("granflow/provenance")
        prov.attrs.create("mode", "analyze", dtype=VLEN)
        f["granflow"].attrs.create("format_version", "2.0", dtype=VLEN)  # io/format_version.hpp
        if args.mode:
            modes = args.mode.split(",")
            prov.attrs.create("input_modes", np.array(modes, dtype="S%d" % max(map(len, modes))))


def truth(args):
    with h5py.File(args.out, "r") as f:
        mode = f["granflow/provenance"].attrs["mode"]
        if mode == "aqs":
            print(int(np.sum(f["granflow/events/strain"][()] > 1.0)))
        else:
            # The drop samples (every 3rd from 2) at strain > 1, counted from their start sample.
            strain = f["granflow/series/strain"][()]
            u = f["granflow/series/potential_energy"][()]
            starts = [i for i in range(len(u) - 1) if u[i + 1] < u[i] and (i == 0 or u[i] >= u[i - 1])]
            print(sum(1 for i in starts if strain[i] > 1.0))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("kind", choices=["md", "aqs", "analysis", "truth"])
    p.add_argument("out")
    p.add_argument("--box", type=float, default=16.0)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--dim", type=int, default=3)
    p.add_argument("--events", type=int, default=1000)
    p.add_argument("--exponent", type=float, default=0.5)
    p.add_argument("--stderr", type=float, default=None)
    p.add_argument("--large-radius", type=float, default=0.7, help="R_L (R_S = 0.5): d_m = 0.5 + R_L")
    p.add_argument("--mean-diameter", type=float, default=None, help="analysis: the /analysis@mean_diameter to record")
    p.add_argument("--mode", default="", help="the inputs' drivers, comma-separated")
    args = p.parse_args()
    {"md": write_md, "aqs": write_aqs, "analysis": write_analysis, "truth": truth}[args.kind](args)


if __name__ == "__main__":
    sys.exit(main())
