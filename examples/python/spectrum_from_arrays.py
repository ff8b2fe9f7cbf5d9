"""The report's E(k) figure (scripts/report: "Energy spectrum E(k) with
fitted and predicted power laws") made from arrays with the Python module:
read a run file's frames, compute E(k) on them, plot E(k) / E(2 pi / L)
against k in 1/d_m with the fitted k^beta over the fit range.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/spectrum_from_arrays.py RUN.h5 -o OUT_DIR
        [--from-strain G] [--fit-k-max K] [--predicted X]

Writes OUT_DIR/spectrum.png and prints beta."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (after the backend is chosen)
import numpy as np  # noqa: E402

import granflow  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", help="a granflow run file (md or aqs)")
    p.add_argument("-o", "--output", required=True, help="folder for spectrum.png")
    p.add_argument("--from-strain", type=float, default=-np.inf, help="first strain analysed")
    p.add_argument("--fit-k-max", type=float, default=None, help="upper end of the fit range (analyze's --fit-k-max)")
    p.add_argument("--predicted", type=float, default=None, help="a predicted exponent d - 1 - d_f to draw")
    a = p.parse_args()

    run = granflow.read_run(a.run)
    frames = run["frames"]
    keep = frames["strain"] >= a.from_strain
    field = frames["velocity"] if "velocity" in frames else frames["displacement"]
    s = granflow.spectrum(frames["position"][keep], field[keep], run["radius"], frames["box_edges"][keep],
                          fit_k_max=a.fit_k_max)

    d_m = run["radius"].min() + run["radius"].max()
    ok = (s["E"] > 0) & (s["k"] > 0)
    k, e_k = s["k"][ok], s["E"][ok]
    kx, ref = k * d_m, e_k[0]  # k in 1/d_m, E relative to its first shell
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    beta = s["exponent"]
    ax.loglog(kx, e_k / ref, "o", ms=3, label=f"beta = {beta:.3g} ± {s['exponent_stderr']:.2g}")
    fit = (k >= s["fit_k_min"] * (1 - 1e-9)) & (k <= s["fit_k_max"] * (1 + 1e-9))
    if np.isfinite(beta) and fit.sum() >= 2:
        amp = np.exp(np.mean(np.log(e_k[fit] / ref) - beta * np.log(kx[fit])))
        ax.loglog(kx[fit], amp * kx[fit] ** beta, "-", lw=1.5, label="fitted k^beta (fit range)")
        if a.predicted is not None:
            mid = np.sqrt(kx[fit][0] * kx[fit][-1])
            ax.loglog(kx[fit], amp * mid ** beta * (kx[fit] / mid) ** a.predicted, ":", lw=1.5,
                      label="predicted k^(d-1-d_f)")
    ax.set_xlabel("k [1/d_m]")
    ax.set_ylabel("E(k) / E(2 pi / L) [1]")
    ax.set_title("Energy spectrum E(k) with fitted and predicted power laws")
    ax.legend(fontsize=7)
    os.makedirs(a.output, exist_ok=True)
    out = os.path.join(a.output, "spectrum.png")
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"beta = {beta:.6g} +- {s['exponent_stderr']:.2g} over {s['snapshots']} frames; wrote '{out}'")


if __name__ == "__main__":
    main()
