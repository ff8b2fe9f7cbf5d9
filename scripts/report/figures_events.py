"""Figures and fitted numbers from `granflow fssa` outputs (docs/physics.md
section 6): raw and collapsed energy-drop CCDFs per size, per route. The fssa
file already holds report units (its datasets carry a `unit` attribute)."""
import math

import numpy as np

import figure as fg


def _colours(n):
    import matplotlib.pyplot as plt
    cmap = plt.get_cmap("plasma")
    return [cmap(0.8 * i / max(1, n - 1)) for i in range(n)]


def _routes(fssas):
    """[(fssa, route name, route)] for every route with at least one size group."""
    return [(f, name, r) for f in fssas for name, r in f.routes.items() if r["sizes"]]


def _panels(items):
    """One row per fssa file, one column per route: [(axis, fssa, route name, route)] and the figure."""
    files = []
    for f, _, _ in items:
        if f not in files:
            files.append(f)
    cols = max(sum(1 for g, _, _ in items if g is f) for f in files)
    fig, axes = fg.grid(len(files), cols)
    out, used = [], set()
    for f in files:
        row = axes[files.index(f)]
        mine = [(n, r) for g, n, r in items if g is f]
        for c, (n, r) in enumerate(mine):
            out.append((row[c], f, n, r))
            used.add((files.index(f), c))
    for i, row in enumerate(axes):
        for c, ax in enumerate(row):
            if (i, c) not in used:
                ax.set_visible(False)
    return fig, out


def _panel_title(f, route):
    import os
    return f"{route} ({os.path.basename(f.path)})"


def _size_label(s):
    at = s["attrs"]
    return f"L = {at.get('box_length', math.nan):.3g} d_m ({at.get('events', '?')} events)"


def raw_ccdfs(fssas, outdir):
    name, title = "ccdf_raw", "Energy-drop CCDFs per size"
    items = _routes(fssas)
    if not items:
        reason = "needs a granflow fssa output" if not fssas else "the fssa output holds no size with events"
        return fg.missing(name, title, reason)
    fig, panels = _panels(items)
    for ax, f, route, r in panels:
        for s, c in zip(r["sizes"], _colours(len(r["sizes"]))):
            cc = s.get("ccdf_energy_drop")
            if not cc or len(cc.get("energy_drop", [])) == 0:
                continue
            ax.loglog(cc["energy_drop"], cc["probability"], "-", color=c, label=_size_label(s))
        unit = next((s["ccdf_energy_drop"]["units"].get("energy_drop") for s in r["sizes"] if "ccdf_energy_drop" in s),
                    "k_s d_m^2")
        ax.set_xlabel(f"Delta E [{unit}]")
        ax.set_ylabel("P(> Delta E) [1]")
        ax.set_title(_panel_title(f, route), fontsize=9)
        ax.legend(fontsize=7)
    return fg.save(fig, outdir, name, title,
                   "Complementary cumulative distribution of the energy drops of the steady state, one line per "
                   "box size L, per route.")


def collapsed_ccdfs(fssas, outdir):
    name, title = "ccdf_collapsed", "Collapsed energy-drop CCDFs"
    items = _routes(fssas)
    if not items:
        reason = "needs a granflow fssa output" if not fssas else "the fssa output holds no size with events"
        return fg.missing(name, title, reason)
    sizes = {len(r["sizes"]) for _, _, r in items}
    if max(sizes) < 2:
        return fg.missing(name, title, "a collapse needs two or more box sizes; the fssa input has one size only")
    fig, panels = _panels(items)
    for ax, f, route, r in panels:
        at = r["attrs"]
        xunit = ""
        fitted = math.isfinite(at.get("d_f", math.nan))
        for s, c in zip(r["sizes"], _colours(len(r["sizes"]))):
            if fitted and "collapsed" in s and len(s["collapsed"].get("x", [])):
                g = s["collapsed"]
                ax.loglog(g["x"], g["ccdf"], "-", color=c, label=_size_label(s))
                xunit = g["units"].get("x", "")
            elif "collapsed_seed" in s and len(s["collapsed_seed"].get("x", [])):
                g = s["collapsed_seed"]
                ax.loglog(g["x"], g["ccdf"], "-", color=c, label=_size_label(s))
                xunit = g["units"].get("x", "")
        if fitted:
            ax.set_title(f"{_panel_title(f, route)}: d_f = {at['d_f']:.3g} [{at.get('d_f_ci_low', math.nan):.3g}, "
                         f"{at.get('d_f_ci_high', math.nan):.3g}]", fontsize=9)
            ax.set_xlabel(f"Delta E / L^d_f [{xunit}]")
        else:
            seed = next((s["collapsed_seed"]["attrs"].get("d_f") for s in r["sizes"] if "collapsed_seed" in s), math.nan)
            ax.set_title(f"{_panel_title(f, route)}: no fit, at the seed's d_f = {seed}", fontsize=9)
            ax.set_xlabel(f"Delta E / L^d_f [{xunit}]")
        ax.set_ylabel("P(> Delta E) [1]")
        ax.legend(fontsize=7)
    return fg.save(fig, outdir, name, title,
                   "The CCDFs against Delta E / L^d_f with the fitted d_f (its bootstrap interval in the title); "
                   "where fssa found no fit, at the seed's d_f.")


def threshold_scan(fssas, outdir):
    name, title = "threshold_scan", "d_f against the energy-drop threshold"
    items = [(f, n, r) for f, n, r in _routes(fssas) if len(r.get("scan", {}).get("multiple", []))]
    if not items:
        return fg.missing(name, title, "needs a granflow fssa output with MD runs (the scan is of the MD cut)")
    fig, panels = _panels(items)
    for ax, f, route, r in panels:
        s = r["scan"]
        merged = np.asarray(s.get("merge_rise", np.zeros(len(s["multiple"])))) > 0
        for sel, style in ((~merged, "-"), (merged, "--")):
            if not sel.any():
                continue
            m = np.asarray(s["multiple"])[sel]
            tag = " (merged)" if style == "--" else ""
            ax.semilogx(m, np.asarray(s["d_f"])[sel], "o" + style, label="joint fit, common cut" + tag)
            ax.semilogx(m, np.asarray(s["d_f_ccdf"])[sel], "s" + style, label="seed's CCDF collapse, common cut" + tag)
            ax.semilogx(m, np.asarray(s["d_f_ccdf_own"])[sel], "^" + style,
                        label="seed's CCDF collapse, per-run cuts" + tag)
        used = r["attrs"].get("drop_threshold_multiple", math.nan)
        if math.isfinite(used):
            ax.axvline(used, color="0.6", lw=0.8)
        ax.set_title(_panel_title(f, route), fontsize=9)
        ax.set_xlabel("threshold [multiples of the largest steady median |dU|]")
        ax.set_ylabel("d_f [1]")
        ax.legend(fontsize=7)
    return fg.save(fig, outdir, name, title,
                   "How each estimator of d_f depends on the noise threshold: point fits at each cut (no bootstrap); "
                   "the grey line is the cut the fssa output used. An estimator that moves with the cut measures "
                   "how the cut scales as much as the avalanches.")


def fits(fssas):
    rows = []
    for f in fssas:
        conf = f.attrs.get("confidence", math.nan)
        for route, r in f.routes.items():
            at = r["attrs"]
            pct = f"({100 * conf:.0f}%)" if math.isfinite(conf) else ""

            def ci(lo, hi):
                a, b = at.get(lo, math.nan), at.get(hi, math.nan)
                return f"[{a:.3g}, {b:.3g}] {pct}" if math.isfinite(a) and math.isfinite(b) else "—"
            note = f"fit {at.get('fit_status', '?')}; {at.get('runs', '?')} runs, {at.get('events', '?')} events"
            rows.append(fg.Fit(f"tau ({route})", at.get("tau", math.nan), ci("tau_ci_low", "tau_ci_high"), "1",
                               f.path, note))
            rows.append(fg.Fit(f"d_f ({route})", at.get("d_f", math.nan), ci("d_f_ci_low", "d_f_ci_high"), "1",
                               f.path, note))
            rows.append(fg.Fit(f"collapse quality ({route})", at.get("collapse_quality", math.nan), "—", "1", f.path,
                               "Houdayer-Hartmann style, smaller is better"))
            rows.append(fg.Fit(f"predicted E(k) exponent d-1-d_f ({route})",
                               at.get("predicted_spectrum_exponent", math.nan), "—", "1", f.path))
            rows.append(fg.Fit(f"measured E(k) exponent ({route})", at.get("measured_spectrum_exponent", math.nan),
                               fg.uncertainty(at.get("measured_spectrum_exponent_stderr", math.nan)), "1", f.path,
                               "from the analyze outputs given to fssa"))
    return rows


def route_ccdf_pairs(fssas):
    """For MD against AQS: [(route, size entry of the largest L)] of every route that has events."""
    out = []
    for f, route, r in _routes(fssas):
        best = max(r["sizes"], key=lambda s: s["attrs"].get("box_length", 0))
        if "ccdf_energy_drop" in best and len(best["ccdf_energy_drop"].get("energy_drop", [])):
            out.append((route, best))
    return out


def ccdf_xy(entry):
    g = entry["ccdf_energy_drop"]
    return np.asarray(g["energy_drop"]), np.asarray(g["probability"])
