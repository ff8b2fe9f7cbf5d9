"""Figures and numbers from md and aqs run files: flow curves from the MD
steady states and MD against AQS (stress-strain, E(k), energy-drop CCDFs)."""
import math

import numpy as np

import figure as fg
import figures_events
import units
from gfinputs import block_mean


def _colours(n, name="viridis"):
    import matplotlib.pyplot as plt
    cmap = plt.get_cmap(name)
    return [cmap(0.85 * i / max(1, n - 1)) for i in range(n)]


def steady_stress(run):
    """(mean, stderr) of the shear stress in report units over strain > steady_strain."""
    m, e = block_mean(run.shear_stress[run.steady()])
    return units.stress(m, run.dimension), units.stress(e, run.dimension)


class Point:
    """The steady-state shear stress of the md runs of one (phi, N, rate), seeds pooled."""

    def __init__(self, runs):
        r0 = runs[0]
        self.volume_fraction, self.particles, self.rate, self.dimension = \
            r0.volume_fraction, r0.particles, r0.rate, r0.dimension
        means, errs = zip(*(steady_stress(r) for r in runs))
        self.seeds = len(runs)
        self.mean = float(np.mean(means))
        if self.seeds >= 2:   # the scatter between seeds
            self.error = float(np.std(means, ddof=1) / math.sqrt(self.seeds))
        else:                 # one run: its block-average error
            self.error = errs[0]


def _md_steady(runs):
    groups = {}
    for r in runs:
        if r.route == "md" and r.steady().any():
            groups.setdefault((round(r.volume_fraction, 6), r.particles, r.rate), []).append(r)
    return [Point(g) for _, g in sorted(groups.items())]


def _err(p):
    return p.error if math.isfinite(p.error) else 0


CAPTION_POOL = ("Mean shear stress over strain > output.steady_strain (each run's stored config); the seeds of one "
                "point are averaged, the error bar is the standard error between seeds (one seed: of 10 block "
                "averages).")


def flow_rate(runs, outdir):
    name, title = "flow_rate", "Flow curve: steady shear stress against shear rate"
    pts = [p for p in _md_steady(runs) if p.rate > 0]
    rates = sorted({p.rate for p in pts})
    if len(rates) < 2:
        return fg.missing(name, title, "needs md runs with a steady state (strain > output.steady_strain) at two or "
                          f"more shear rates; have {len(rates)} rate(s)")
    d = pts[0].dimension
    fig, (ax,) = fg.new()
    groups = sorted({(round(p.volume_fraction, 6), p.particles) for p in pts})
    for (phi, n), c in zip(groups, _colours(len(groups))):
        sel = sorted([p for p in pts if (round(p.volume_fraction, 6), p.particles) == (phi, n)], key=lambda p: p.rate)
        ax.errorbar([p.rate for p in sel], [p.mean for p in sel], yerr=[_err(p) for p in sel], fmt="o-", capsize=3,
                    color=c, label=f"phi = {phi:.3f}, N = {n} ({sel[0].seeds} seeds)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("shear rate gammadot t0 [1]")
    ax.set_ylabel(f"shear stress [{units.stress_unit(d)}]")
    ax.legend(fontsize=8)
    return fg.save(fig, outdir, name, title, CAPTION_POOL)


def flow_phi(runs, outdir):
    name, title = "flow_phi", "Steady shear stress against volume fraction"
    pts = _md_steady(runs)
    phis = sorted({round(p.volume_fraction, 6) for p in pts})
    if len(phis) < 2:
        return fg.missing(name, title, "needs md runs with a steady state at two or more volume fractions; have "
                          f"{len(phis)}")
    d = pts[0].dimension
    fig, (ax,) = fg.new()
    groups = sorted({(p.rate, p.particles) for p in pts})
    for (rate, n), c in zip(groups, _colours(len(groups))):
        sel = sorted([p for p in pts if (p.rate, p.particles) == (rate, n)], key=lambda p: p.volume_fraction)
        ax.errorbar([p.volume_fraction for p in sel], [p.mean for p in sel], yerr=[_err(p) for p in sel], fmt="o-",
                    capsize=3, color=c, label=f"gammadot t0 = {rate:g}, N = {n}")
    ax.set_yscale("log")
    ax.set_xlabel("phi [1]")
    ax.set_ylabel(f"shear stress [{units.stress_unit(d)}]")
    ax.legend(fontsize=8)
    return fg.save(fig, outdir, name, title, CAPTION_POOL + " One line per rate and size.")


def stress_strain(runs, outdir):
    name, title = "md_aqs_stress", "MD against AQS: shear stress against strain"
    md = [r for r in runs if r.route == "md"]
    aqs = [r for r in runs if r.route == "aqs"]
    if not md or not aqs:
        return fg.missing(name, title, f"needs md and aqs run files; have {len(md)} md and {len(aqs)} aqs")
    d = runs[0].dimension
    # The largest phi and N that both routes have (else the largest of each).
    both = {(round(r.volume_fraction, 6), r.particles) for r in md} & {(round(r.volume_fraction, 6), r.particles)
                                                                       for r in aqs}
    if both:
        key = max(both)
        md = [r for r in md if (round(r.volume_fraction, 6), r.particles) == key]
        aqs = [r for r in aqs if (round(r.volume_fraction, 6), r.particles) == key]
    fig, (ax,) = fg.new(width=7.5)
    shown = md[:4] + aqs[:4]
    for r, c in zip(shown, _colours(len(shown), "tab10")):
        style = "-" if r.route == "md" else "-"
        ax.plot(r.strain, units.stress(r.shear_stress, d), style, lw=0.8 if r.route == "md" else 1.2, color=c,
                label=r.label())
    ax.axvline(shown[0].steady_strain, color="grey", ls=":", lw=1, label="steady-state start")
    ax.set_xlabel("strain gamma [1]")
    ax.set_ylabel(f"shear stress [{units.stress_unit(d)}]")
    ax.legend(fontsize=7)
    more = len(md) + len(aqs) - len(shown)
    return fg.save(fig, outdir, name, title,
                   "Shear stress of md runs (sampled series) and aqs runs (one point per minimised step)"
                   + (f"; {more} more runs not drawn." if more > 0 else "."))


def spectra(analyses, outdir):
    name, title = "md_aqs_spectrum", "MD against AQS: E(k)"
    md = [a for a in analyses if a.route == "md" and "spectrum" in a.groups]
    aqs = [a for a in analyses if a.route == "aqs" and "spectrum" in a.groups]
    if not md or not aqs:
        return fg.missing(name, title, f"needs analyze outputs of md and of aqs runs with the spectrum part; have "
                          f"{len(md)} md and {len(aqs)} aqs")
    fig, (ax,) = fg.new()
    for a, c in zip(md[:4] + aqs[:4], _colours(len(md[:4] + aqs[:4]), "tab10")):
        k, e = np.asarray(a.groups["spectrum"]["k"]), np.asarray(a.groups["spectrum"]["E"])
        ok = (k > 0) & (e > 0)
        if not ok.any():
            continue
        beta = a.groups["spectrum"]["attrs"].get("exponent", math.nan)
        ax.loglog(units.wavenumber(k[ok]), e[ok] / e[ok][0], "o-" if a.route == "md" else "s--", ms=3, color=c,
                  label=f"{a.label()}: beta = {beta:.3g}")
    ax.set_xlabel("k [1/d_m]")
    ax.set_ylabel("E(k) / E(2 pi / L) [1]")
    ax.legend(fontsize=7)
    return fg.save(fig, outdir, name, title, "Spectra of the nonaffine velocity (md) and of the nonaffine "
                   "displacement per step (aqs), each normalised by its first shell.")


def ccdfs(fssas, outdir):
    name, title = "md_aqs_ccdf", "MD against AQS: energy-drop CCDFs at the largest size"
    pairs = figures_events.route_ccdf_pairs(fssas)
    routes = {p[0] for p in pairs}
    if not {"md", "aqs"} <= routes:
        return fg.missing(name, title, "needs fssa results with events of both routes; have "
                          + (", ".join(sorted(routes)) or "none"))
    fig, (ax,) = fg.new()
    for (route, entry), c in zip(pairs, _colours(len(pairs), "tab10")):
        x, p = figures_events.ccdf_xy(entry)
        ax.loglog(x, p, "-", color=c, label=f"{route}, L = {entry['attrs'].get('box_length', math.nan):.3g} d_m "
                  f"({entry['attrs'].get('events', '?')} events)")
    ax.set_xlabel("Delta E [k_s d_m^2]")
    ax.set_ylabel("P(> Delta E) [1]")
    ax.legend(fontsize=8)
    return fg.save(fig, outdir, name, title, "Energy-drop CCDFs of both routes at their largest box size.")


def fits(runs):
    rows = []
    for r in runs:
        if not r.steady().any():
            continue
        m, e = steady_stress(r)
        unit = units.stress_unit(r.dimension)
        rows.append(fg.Fit(f"steady shear stress ({r.label()})", m, fg.uncertainty(e), unit, r.path,
                           f"strain > {r.steady_strain:g}, 10 block averages"))
        pm, pe = block_mean(r.pressure[r.steady()])
        if math.isfinite(pm):
            rows.append(fg.Fit(f"steady pressure ({r.label()})", units.stress(pm, r.dimension),
                               fg.uncertainty(units.stress(pe, r.dimension)), unit, r.path))
    return rows


def notes(runs):
    out = []
    for r in runs:
        if not r.steady().any():
            out.append(f"'{r.path}' does not reach the steady state (strain {r.strain[-1] if len(r.strain) else 0:.3g}"
                       f" <= output.steady_strain {r.steady_strain:g}): no steady-state numbers")
        if r.route == "aqs" and r.events == 0:
            out.append(f"'{r.path}' (aqs) has no events")
        if not r.finished:
            out.append(f"'{r.path}' is unfinished (its strain stops short of shear.strain)")
    return out
