"""The report's first table: the study's question, does E(k) ~ k^(d - 1 - d_f)
hold? Per route, phi and N: the measured beta (primary estimator, with its
jackknife interval), d_f by the joint fit and by the seed's CCDF collapse
(bootstrap intervals), the predicted d - 1 - d_f of each, and whether
measured and predicted agree within their errors."""
import math


def _fmt(v, lo=None, hi=None, err=None):
    if not isinstance(v, (int, float)) or not math.isfinite(v):
        return "n/a"
    if err is not None and isinstance(err, (int, float)) and math.isfinite(err):
        return f"{v:.3f} ± {err:.3f}"
    if lo is not None and isinstance(lo, (int, float)) and math.isfinite(lo) and math.isfinite(hi):
        return f"{v:.3f} [{lo:.3f}, {hi:.3f}]"
    return f"{v:.3f}"


def _agrees(beta, beta_err, pred, lo, hi):
    """Within errors: the predicted interval widened by 2 standard errors of beta contains beta."""
    vals = (beta, beta_err, pred, lo, hi)
    if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in vals):
        return "n/a"
    return "yes" if lo - 2 * beta_err <= beta <= hi + 2 * beta_err else "no"


def rows(analyses, fssas):
    """One row per analysis with a spectrum; d_f from a fssa output of its route and phi when there is one."""
    out = []
    for a in sorted(analyses, key=lambda a: (a.route, a.volume_fraction, a.particles)):
        if "spectrum" not in a.groups:
            continue
        at = a.groups["spectrum"]["attrs"]
        beta, err = at.get("exponent", math.nan), at.get("exponent_stderr", math.nan)
        fit = None
        for f in fssas:  # the fssa of this route at this phi (any, when its phi is unknown)
            r = f.routes.get(a.route)
            phi = f.volume_fraction
            if r is not None and (not math.isfinite(phi) or abs(phi - a.volume_fraction) < 1e-6):
                fit = r["attrs"]
                break
        g = fit or {}
        pj = (g.get("predicted_spectrum_exponent", math.nan), g.get("predicted_spectrum_exponent_ci_low", math.nan),
              g.get("predicted_spectrum_exponent_ci_high", math.nan))
        pc = (g.get("predicted_spectrum_exponent_ccdf", math.nan),
              g.get("predicted_spectrum_exponent_ccdf_ci_low", math.nan),
              g.get("predicted_spectrum_exponent_ccdf_ci_high", math.nan))
        out.append([a.route, f"{a.volume_fraction:.3f}", str(a.particles), _fmt(beta, err=err),
                    _fmt(at.get("exponent_shell_centre", math.nan)),
                    _fmt(g.get("d_f", math.nan), g.get("d_f_ci_low", math.nan), g.get("d_f_ci_high", math.nan)),
                    _fmt(g.get("d_f_ccdf", math.nan), g.get("d_f_ccdf_ci_low", math.nan),
                         g.get("d_f_ccdf_ci_high", math.nan)),
                    _fmt(*pj), _agrees(beta, err, *pj), _fmt(*pc), _agrees(beta, err, *pc)])
    return out


HEADER = ["route", "phi", "N", "beta (shell-averaged fit ± jackknife)", "beta at shell centres (seed)",
          "d_f joint fit [95%]", "d_f seed's CCDF collapse [95%]", "d - 1 - d_f (joint)", "agrees",
          "d - 1 - d_f (CCDF)", "agrees"]
