"""Figures and fitted numbers from `granflow analyze` outputs (docs/physics.md
section 5): velocity and vorticity PDFs, C(r) and xi_S, E(k), vortex
clusters and psi(N_C)."""
import math

import numpy as np

import figure as fg
import units

SEED_D_F = {3: 1.5, 2: 1.2}


def _part(a, name):
    return a.groups.get(name)


def _with(analyses, name):
    return [a for a in analyses if _part(a, name) is not None]


def _colours(n):
    import matplotlib.pyplot as plt
    cmap = plt.get_cmap("viridis")
    return [cmap(0.85 * i / max(1, n - 1)) for i in range(n)]


def pdfs(analyses, which, outdir):
    name, field, sym = ("pdf_du", "du", "du") if which == "du" else ("pdf_omega", "omega", "omega")
    title = "Velocity PDFs (nonaffine du)" if which == "du" else "Vorticity PDFs (coarse-grained omega)"
    have = [a for a in _with(analyses, "pdf") if field in a.groups["pdf"]]
    if not have:
        return fg.missing(name, title, "needs a granflow analyze output with the pdf part")
    axes_names = [k for k in ("x", "y", "z") if k in have[0].groups["pdf"][field]]
    fig, axes = fg.new(len(axes_names), width=4.4, height=4.0)
    cols = _colours(len(have))
    for ax, comp in zip(axes, axes_names):
        for a, c in zip(have, cols):
            p = a.groups["pdf"][field].get(comp)
            if p is None:
                continue
            x, y = np.asarray(p["x_scaled"]), np.asarray(p["pdf_scaled"])
            ok = y > 0
            ax.semilogy(x[ok], y[ok], "o", ms=3, color=c,
                        label=f"{a.label()} (kurtosis {p['attrs'].get('kurtosis', math.nan):.2f})")
        g = have[0].groups["pdf"][field][comp]
        ax.semilogy(g["x_scaled"], g["gaussian_scaled"], "k--", lw=1, label="Gaussian")
        ax.set_xlabel(f"{sym}_{comp} / std [1]")
        ax.set_ylabel(f"P({sym}_{comp} / std) [1]")
        ax.set_title(f"{sym}_{comp}")
    axes[0].legend(fontsize=7)
    return fg.save(fig, outdir, name, title,
                   "PDFs of each component scaled by its standard deviation, pooled over the snapshots of each "
                   "analysis, with the unit Gaussian; the kurtosis is 3 for a Gaussian.")


def _tail_fit_line(r, c, xi, r_min, r_max):
    """The exponential of the stored xi through the points the fit used (same selection as the C++ fit)."""
    xs, ys = [], []
    for rb, cb in zip(r, c):
        if rb < r_min:
            continue
        if rb > r_max or not cb > 0:
            break
        xs.append(rb)
        ys.append(math.log(cb))
    if len(xs) < 3 or not math.isfinite(xi):
        return None
    xs = np.array(xs)
    log_a = np.mean(np.array(ys) + xs / xi)
    return xs, np.exp(log_a - xs / xi)


def correlation(analyses, outdir):
    name, title = "correlation", "Velocity correlation C(r) with exponential fits"
    have = _with(analyses, "correlation")
    if not have:
        return fg.missing(name, title, "needs a granflow analyze output with the correlation part")
    fig, (ax,) = fg.new()
    for a, c in zip(have, _colours(len(have))):
        g = a.groups["correlation"]
        r = np.asarray(g["r"])
        cp = np.asarray(g["C_pair"])
        ok = cp > 0
        xi = g["attrs"].get("xi_s_pair", g["attrs"].get("xi_s", math.nan))
        ax.semilogy(units.length(r[ok]), cp[ok], "o", ms=3, color=c,
                    label=f"{a.label()}: xi_S = {units.length(xi):.3g} d_m")
        r_min = float(a.options.get("xi_r_min", units.D_M))
        r_max_opt = a.options.get("xi_r_max")
        r_max = float(r_max_opt) if isinstance(r_max_opt, (int, float)) and math.isfinite(r_max_opt) else \
            float(g["attrs"].get("r_max", r[-1]))
        line = _tail_fit_line(r, cp, xi, r_min, r_max)
        if line is not None:
            ax.semilogy(units.length(line[0]), line[1], "-", color=c, lw=1.2)
    ax.set_xlabel("r [d_m]")
    ax.set_ylabel("C_pair(r) [1]")
    ax.legend(fontsize=7)
    return fg.save(fig, outdir, name, title,
                   "Pair form of the nonaffine velocity correlation (points, C > 0 only) and the exponential fit "
                   "C ~ exp(-r/xi_S) of its tail (lines, over the points the fit used).")


def _against_phi(analyses, outdir, name, title, value_fn, ylabel, caption):
    pts = [(a, *value_fn(a)) for a in analyses]
    pts = [p for p in pts if math.isfinite(p[1])]
    phis = sorted({round(p[0].volume_fraction, 6) for p in pts})
    if len(phis) < 2:
        have = ", ".join(f"{x:.3f}" for x in phis) or "none with a finite value"
        return fg.missing(name, title, f"needs analyses at two or more volume fractions; have phi = {have}")
    fig, (ax,) = fg.new()
    groups = sorted({p[0].series() for p in pts})
    for label, c in zip(groups, _colours(len(groups))):
        sel = sorted([p for p in pts if p[0].series() == label], key=lambda p: p[0].volume_fraction)
        x = [p[0].volume_fraction for p in sel]
        y = [p[1] for p in sel]
        e = [p[2] if math.isfinite(p[2]) else 0 for p in sel]
        ax.errorbar(x, y, yerr=e, fmt="o-", ms=4, capsize=3, color=c, label=label)
    ax.set_xlabel("phi [1]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    return fg.save(fig, outdir, name, title, caption)


def xi_s_against_phi(analyses, outdir):
    def value(a):
        at = a.groups["correlation"]["attrs"]
        return units.length(at.get(key, math.nan)), units.length(at.get(key + "_stderr", math.nan))
    have = _with(analyses, "correlation")
    # The seed's C(r) fit where two phi have one; else the pair form's, named in the caption.
    phis = {round(a.volume_fraction, 6) for a in have
            if math.isfinite(a.groups["correlation"]["attrs"].get("xi_s", math.nan))}
    key = "xi_s" if len(phis) >= 2 else "xi_s_pair"
    source = "the weighted exponential fit of C(r)" if key == "xi_s" else \
        "the exponential fit of C_pair(r) (C(r) has a tail above 2 standard errors at fewer than two phi)"
    return _against_phi(have, outdir, "xi_s_phi", "Correlation length xi_S against phi",
                        value, "xi_S [d_m]", f"xi_S from {source}, with its standard error.")


def _predicted(a, fssas):
    """(exponent, where it comes from): d - 1 - d_f from a fssa fit of the same route, else the seed's d_f."""
    for f in fssas:
        r = f.routes.get(a.route)
        if r and math.isfinite(r["attrs"].get("d_f", math.nan)):
            return a.dimension - 1 - r["attrs"]["d_f"], f"d - 1 - d_f with d_f = {r['attrs']['d_f']:.3g} (fssa)"
    d_f = SEED_D_F[a.dimension]
    return a.dimension - 1 - d_f, f"d - 1 - d_f with the seed's d_f = {d_f}"


def spectrum(analyses, fssas, outdir):
    name, title = "spectrum", "Energy spectrum E(k) with fitted and predicted power laws"
    have = _with(analyses, "spectrum")
    if not have:
        return fg.missing(name, title, "needs a granflow analyze output with the spectrum part")
    fig, (ax,) = fg.new(width=7.0, height=4.8)
    for a, c in zip(have, _colours(len(have))):
        g = a.groups["spectrum"]
        k, e_k = np.asarray(g["k"]), np.asarray(g["E"])
        ok = (e_k > 0) & (k > 0)
        if not ok.any():
            continue
        k, e_k = k[ok], e_k[ok]
        ref = e_k[0]
        beta = g["attrs"].get("exponent", math.nan)
        kx = units.wavenumber(k)
        ax.loglog(kx, e_k / ref, "o", ms=3, color=c,
                  label=f"{a.label()}: beta = {beta:.3g} ± {g['attrs'].get('exponent_stderr', math.nan):.2g}")
        lo, hi = g["attrs"].get("fit_k_min", math.nan), g["attrs"].get("fit_k_max", math.nan)
        sel = (k >= lo * (1 - 1e-9)) & (k <= hi * (1 + 1e-9))
        if math.isfinite(beta) and sel.sum() >= 2:
            amp = np.exp(np.mean(np.log(e_k[sel] / ref) - beta * np.log(kx[sel])))
            ax.loglog(kx[sel], amp * kx[sel] ** beta, "-", color=c, lw=1.5)
            pred, _ = _predicted(a, fssas)
            mid = math.sqrt(kx[sel][0] * kx[sel][-1])
            y_mid = amp * mid ** beta
            ax.loglog(kx[sel], y_mid * (kx[sel] / mid) ** pred, ":", color=c, lw=1.5)
    ax.plot([], [], "k-", label="fitted k^beta (fit range)")
    ax.plot([], [], "k:", label="predicted k^(d-1-d_f)")
    ax.set_xlabel("k [1/d_m]")
    ax.set_ylabel("E(k) / E(2 pi / L) [1]")
    ax.legend(fontsize=7)
    sources = sorted({_predicted(a, fssas)[1] for a in have})
    return fg.save(fig, outdir, name, title,
                   "E(k) per shell normalised by its first shell; solid: the least-squares power law over the fit "
                   "range; dotted: the predicted exponent (" + "; ".join(sources) + "), drawn through the middle "
                   "of the fitted line.")


def clusters(analyses, outdir):
    name, title = "clusters", "Vortex-cluster sizes P(N_C) with maximum-likelihood fits"
    have = [a for a in _with(analyses, "clusters") if len(a.groups["clusters"].get("N_C", [])) > 0]
    if not have:
        return fg.missing(name, title, "needs a granflow analyze output with the clusters part (and clusters)")
    fig, (ax,) = fg.new()
    for a, c in zip(have, _colours(len(have))):
        g = a.groups["clusters"]
        n, p = np.asarray(g["N_C"], dtype=float), np.asarray(g["P"], dtype=float)
        ok = p > 0
        at = g["attrs"]
        alpha, nu = at.get("alpha", math.nan), at.get("nu", math.nan)
        ax.loglog(n[ok], p[ok], "o", ms=3, color=c,
                  label=f"{a.label()}: alpha = {alpha:.3g}, nu_C = {nu:.3g}")
        m = ok & (n >= at.get("fit_min_size", 1))
        if math.isfinite(alpha) and math.isfinite(nu) and m.sum() >= 1:
            shape = n[m] ** -alpha * np.exp(-n[m] / nu)
            amp = math.exp(float(np.mean(np.log(p[m]) - np.log(shape))))
            ax.loglog(n[m], amp * shape, "-", color=c, lw=1.2)
    ax.set_xlabel("N_C [particles]")
    ax.set_ylabel("P(N_C) [1/particles]")
    ax.legend(fontsize=7)
    return fg.save(fig, outdir, name, title,
                   "Size distribution of vortex clusters (log bins) and the maximum-likelihood fit "
                   "N_C^-alpha exp(-N_C/nu_C) (lines; amplitude matched to the points at N_C >= the fit's minimum).")


def xi_c_against_phi(analyses, outdir):
    def value(a):
        at = a.groups["clusters"]["attrs"]
        xi, nu, nu_e = at.get("xi_c", math.nan), at.get("nu", math.nan), at.get("nu_stderr", math.nan)
        err = xi * nu_e / (a.dimension * nu) if nu and math.isfinite(nu_e) else math.nan
        return xi, err
    return _against_phi(_with(analyses, "clusters"), outdir, "xi_c_phi", "Cluster length xi_C = nu_C^(1/d) against phi",
                        value, "xi_C [particles^(1/d)]",
                        "xi_C = nu_C^(1/d) from the cluster-size fit; the error propagates that of nu_C.")


def psi(analyses, outdir):
    name, title = "psi", "Polar order psi(N_C) of vortex clusters"
    have = [a for a in _with(analyses, "clusters") if len(a.groups["clusters"].get("psi", [])) > 0]
    if not have:
        return fg.missing(name, title, "needs a granflow analyze output with the clusters part (and clusters)")
    fig, (ax,) = fg.new()
    for a, c in zip(have, _colours(len(have))):
        g = a.groups["clusters"]
        n, ps = np.asarray(g["N_C"], dtype=float), np.asarray(g["psi"], dtype=float)
        ok = np.isfinite(ps) & (n > 0)
        ax.semilogx(n[ok], ps[ok], "o-", ms=3, color=c,
                    label=f"{a.label()}: multiaxial {g['attrs'].get('multiaxial_fraction', math.nan):.2f}")
    psi_c = have[0].groups["clusters"]["attrs"].get("psi_c", math.nan)
    ax.axhline(psi_c, color="k", ls="--", lw=1, label=f"psi_c = cos(theta_c) = {psi_c:.3f}")
    ax.set_xlabel("N_C [particles]")
    ax.set_ylabel("psi(N_C) [1]")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=7)
    return fg.save(fig, outdir, name, title,
                   "Mean polar order of the clusters of each size; clusters below psi_c are multiaxial (the legend "
                   "gives their fraction among clusters with N_C >= 2).")


def fits(analyses):
    rows = []
    for a in analyses:
        src = a.path
        g = a.groups
        if "spectrum" in g:
            at = g["spectrum"]["attrs"]
            window = (f"k in [{units.wavenumber(at.get('fit_k_min', math.nan)):.3g}, "
                      f"{units.wavenumber(at.get('fit_k_max', math.nan)):.3g}] 1/d_m, {at.get('fit_shells', '?')} shells")
            rows.append(fg.Fit(f"beta, E(k) ~ k^beta, shell-averaged fit ({a.label()})", at.get("exponent", math.nan),
                               fg.uncertainty(at.get("exponent_stderr")), "1", src, window + ", block jackknife"))
            for key, what in (("shell_mean_k", "at shell mean |k|"), ("shell_centre", "at shell centres (seed)")):
                rows.append(fg.Fit(f"beta {what} ({a.label()})", at.get(f"exponent_{key}", math.nan),
                                   fg.uncertainty(at.get(f"exponent_{key}_stderr")), "1", src, window))
            w = g["spectrum"].get("windows", {})
            for lo, hi, b, e in zip(w.get("k_min", []), w.get("k_max", []), w.get("exponent", []),
                                    w.get("exponent_stderr", [])):
                rows.append(fg.Fit(f"beta over a window ({a.label()})", float(b), fg.uncertainty(float(e)), "1", src,
                                   f"k in [{units.wavenumber(lo):.3g}, {units.wavenumber(hi):.3g}] 1/d_m"))
        if "correlation" in g:
            at = g["correlation"]["attrs"]
            rows.append(fg.Fit(f"xi_S from C(r), weighted ({a.label()})", units.length(at.get("xi_s", math.nan)),
                               fg.uncertainty(units.length(at.get("xi_s_stderr", math.nan))), units.LENGTH, src,
                               f"{at.get('xi_s_points', '?')} points, r in [{units.length(at.get('xi_s_r_min', math.nan)):.3g}, "
                               f"{units.length(at.get('xi_s_r_max', math.nan)):.3g}] d_m"))
            rows.append(fg.Fit(f"xi_S from C_pair ({a.label()})", units.length(at.get("xi_s_pair", math.nan)),
                               fg.uncertainty(units.length(at.get("xi_s_pair_stderr", math.nan))), units.LENGTH, src))
            rows.append(fg.Fit(f"xi_S from C_field ({a.label()})", units.length(at.get("xi_s_field", math.nan)),
                               fg.uncertainty(units.length(at.get("xi_s_field_stderr", math.nan))), units.LENGTH, src))
        if "clusters" in g:
            at = g["clusters"]["attrs"]
            rows.append(fg.Fit(f"alpha, P(N_C) ({a.label()})", at.get("alpha", math.nan),
                               fg.uncertainty(at.get("alpha_bootstrap_stderr", at.get("alpha_stderr"))), "1", src,
                               f"N_C >= {at.get('fit_min_size', '?')} (KS distance {at.get('ks_distance', math.nan):.3g}), "
                               "bootstrap over snapshots"))
            rows.append(fg.Fit(f"nu_C ({a.label()})", at.get("nu", math.nan), fg.uncertainty(at.get("nu_stderr")),
                               "particles", src, "fit converged" if at.get("fit_converged", 0) else "fit not converged"))
            rows.append(fg.Fit(f"xi_C = nu_C^(1/d) ({a.label()})", at.get("xi_c", math.nan), "—",
                               "particles^(1/d)", src))
            rows.append(fg.Fit(f"multiaxial fraction ({a.label()})", at.get("multiaxial_fraction", math.nan), "—",
                               "1", src, f"psi_c = {at.get('psi_c', math.nan):.3f}"))
        if "pdf" in g and "du" in g["pdf"]:
            for comp, p in g["pdf"]["du"].items():
                if comp in ("x", "y", "z"):
                    rows.append(fg.Fit(f"kurtosis of du_{comp} ({a.label()})", p["attrs"].get("kurtosis", math.nan),
                                       "—", "1", src, "Gaussian: 3"))
                    rows.append(fg.Fit(f"std of du_{comp} ({a.label()})",
                                       units.velocity(p["attrs"].get("std", math.nan)), "—", units.VELOCITY, src))
    return rows
