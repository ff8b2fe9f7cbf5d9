#include "avalanche/collapse.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow::avalanche {
namespace {

struct LogCurve {
  std::vector<double> x, y, dy;
};

std::vector<LogCurve> scaled(const std::vector<SizeCurve>& curves, double tau, double d_f) {
  std::vector<LogCurve> out(curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const double lnL = std::log(curves[c].box_length);
    const Density& d = curves[c].density;
    for (std::size_t i = 0; i < d.size.size(); ++i) {
      out[c].x.push_back(std::log(d.size[i]) - d_f * lnL);
      out[c].y.push_back(std::log(d.density[i]) + d_f * tau * lnL);
      out[c].dy.push_back(d.error[i] / d.density[i]);
    }
  }
  return out;
}

// Median spacing of ln S within the curves: the kernel width. It does not
// depend on (tau, d_f), which only shift whole curves.
double kernel_width(const std::vector<LogCurve>& curves) {
  std::vector<double> gaps;
  for (const auto& c : curves)
    for (std::size_t i = 1; i < c.x.size(); ++i) gaps.push_back(c.x[i] - c.x[i - 1]);
  if (gaps.empty()) return 1.0;
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
  return gaps[gaps.size() / 2];
}

// The master curve at x0 from the other sizes' points: a local linear fit
// with weights K(x - x0) / dy^2 (Gaussian kernel K). Returns the value, its
// variance (the smoother's weights applied to the points' errors) and how
// much kernel mass lies left and right of x0, which says whether x0 is
// inside the other curves (interpolation) rather than beyond them.
struct LocalFit {
  double value = 0, variance = 0, left = 0, right = 0;
  bool ok = false;
};
LocalFit local_fit(const std::vector<LogCurve>& curves, std::size_t skip, double x0, double h) {
  LocalFit f;
  double s0 = 0, s1 = 0, s2 = 0;
  struct Near {
    double u, y, dy, w;
  };
  thread_local std::vector<Near> near;
  near.clear();
  for (std::size_t o = 0; o < curves.size(); ++o) {
    if (o == skip) continue;
    const auto& xs = curves[o].x;
    // Beyond 4h the kernel is below 4e-4: leaving those out moves nothing.
    auto it = std::lower_bound(xs.begin(), xs.end(), x0 - 4 * h);
    for (auto k = static_cast<std::size_t>(it - xs.begin()); k < xs.size() && xs[k] <= x0 + 4 * h; ++k) {
      const double u = xs[k] - x0;
      const double kern = std::exp(-0.5 * u * u / (h * h));
      // A point near x0 counts to both sides (a ramp over |u| < h/2), so
      // the side masses do not jump when a point passes x0.
      const double left_share = std::clamp(0.5 - u / h, 0.0, 1.0);
      f.left += kern * left_share;
      f.right += kern * (1 - left_share);
      const double w = kern / (curves[o].dy[k] * curves[o].dy[k]);
      near.push_back({u, curves[o].y[k], curves[o].dy[k], w});
      s0 += w;
      s1 += w * u;
      s2 += w * u * u;
    }
  }
  const double det = s0 * s2 - s1 * s1;
  if (near.size() < 2 || !(det > 1e-12 * s0 * s2)) return f;
  for (const Near& n : near) {
    const double l = n.w * (s2 - s1 * n.u) / det;  // the smoother's weight of this point
    f.value += l * n.y;
    f.variance += l * l * n.dy * n.dy;
  }
  f.ok = true;
  return f;
}

}  // namespace

double collapse_quality(const std::vector<SizeCurve>& curves, double tau, double d_f, std::size_t* points_used) {
  const std::vector<LogCurve> logc = scaled(curves, tau, d_f);
  const double h = kernel_width(logc);
  // A point counts fully once the others have about one point within h on
  // each side; its weight grows smoothly from zero, so the quality is a
  // continuous function of (tau, d_f) rather than jumping as points enter.
  constexpr double kFullMass = 0.6;
  std::size_t total = 0, used = 0;
  double sum = 0, weight = 0;
  for (std::size_t c = 0; c < logc.size(); ++c) {
    total += logc[c].x.size();
    for (std::size_t i = 0; i < logc[c].x.size(); ++i) {
      const LocalFit f = local_fit(logc, c, logc[c].x[i], h);
      if (!f.ok) continue;
      const double omega = std::min(1.0, f.left / kFullMass) * std::min(1.0, f.right / kFullMass);
      if (omega <= 0) continue;
      const double r = logc[c].y[i] - f.value;
      sum += omega * r * r / (logc[c].dy[i] * logc[c].dy[i] + f.variance);
      weight += omega;
      ++used;
    }
  }
  if (points_used) *points_used = used;
  // Too little overlap says nothing about a collapse: refuse it.
  const double min_weight = std::max(4.0, static_cast<double>(total) / 4);
  if (weight < min_weight) return std::numeric_limits<double>::infinity();
  return sum / weight;
}

std::optional<CollapseFit> fit_collapse(const std::vector<SizeCurve>& curves, const CollapseBounds& bounds,
                                        std::optional<Start> start) {
  return start ? fit_collapse(curves, bounds, FitStarts{0, {*start}}) : fit_collapse(curves, bounds, FitStarts{});
}

std::optional<CollapseFit> fit_collapse(const std::vector<SizeCurve>& curves, const CollapseBounds& b,
                                        const FitStarts& starts) {
  std::size_t sizes = 0;
  for (const auto& c : curves) sizes += c.density.size.size() >= 2 ? 1 : 0;
  if (sizes < 2) return std::nullopt;
  CollapseFit best;
  best.quality = std::numeric_limits<double>::infinity();
  constexpr int kGrid = 13;  // the Nelder-Mead step is half this grid's spacing
  auto try_start = [&](double tau, double d_f) {
    tau = std::clamp(tau, b.tau_min, b.tau_max);
    d_f = std::clamp(d_f, b.d_f_min, b.d_f_max);
    const double q = collapse_quality(curves, tau, d_f);
    ++best.evaluations;
    if (q < best.quality) {
      best.quality = q;
      best.tau = tau;
      best.d_f = d_f;
    }
  };
  for (const Start& p : starts.points) try_start(p.tau, p.d_f);
  for (int i = 0; i < starts.grid; ++i)
    for (int j = 0; j < starts.grid; ++j)
      try_start(b.tau_min + (b.tau_max - b.tau_min) * i / (starts.grid - 1),
                b.d_f_min + (b.d_f_max - b.d_f_min) * j / (starts.grid - 1));
  if (!std::isfinite(best.quality)) return std::nullopt;

  struct Context {
    const std::vector<SizeCurve>* curves;
    std::size_t evaluations = 0;
  } ctx{&curves};
  nlopt::opt opt(nlopt::LN_NELDERMEAD, 2);
  opt.set_lower_bounds({b.tau_min, b.d_f_min});
  opt.set_upper_bounds({b.tau_max, b.d_f_max});
  opt.set_min_objective(
      [](const std::vector<double>& p, std::vector<double>&, void* data) {
        auto* c = static_cast<Context*>(data);
        ++c->evaluations;
        const double q = collapse_quality(*c->curves, p[0], p[1]);
        return std::isfinite(q) ? q : 1e300;  // NLopt wants finite values
      },
      &ctx);
  opt.set_initial_step({(b.tau_max - b.tau_min) / (kGrid - 1) / 2, (b.d_f_max - b.d_f_min) / (kGrid - 1) / 2});
  opt.set_xtol_abs(1e-5);
  opt.set_maxeval(3000);
  std::vector<double> p{best.tau, best.d_f};
  double q = best.quality;
  try {
    opt.optimize(p, q);
  } catch (const nlopt::roundoff_limited&) {
    // The simplex is at the noise floor of the quality: p is the result.
  }
  best.evaluations += ctx.evaluations;
  const double final_q = collapse_quality(curves, p[0], p[1], &best.points_used);
  if (final_q <= best.quality) {
    best.tau = p[0];
    best.d_f = p[1];
    best.quality = final_q;
  } else {
    collapse_quality(curves, best.tau, best.d_f, &best.points_used);
  }
  return best;
}

}  // namespace granflow::avalanche
