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

// Weighted straight line through (x, y, 1/dy^2) evaluated at x0: value and variance.
struct LineValue {
  double value, variance;
};
std::optional<LineValue> local_line(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& dy, double x0) {
  double sw = 0, swx = 0, swxx = 0, swy = 0, swxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double w = 1.0 / (dy[k] * dy[k]);
    const double u = x[k] - x0;
    sw += w;
    swx += w * u;
    swxx += w * u * u;
    swy += w * y[k];
    swxy += w * u * y[k];
  }
  if (sw <= 0) return std::nullopt;
  const double det = sw * swxx - swx * swx;
  // All neighbours at one X (or nearly): a weighted mean is the best line.
  if (!(det > 1e-12 * sw * swxx) || swxx == 0) return LineValue{swy / sw, 1.0 / sw};
  return LineValue{(swxx * swy - swx * swxy) / det, swxx / det};
}

}  // namespace

double collapse_quality(const std::vector<SizeCurve>& curves, double tau, double d_f,
                        std::size_t* points_used) {
  const std::vector<LogCurve> logc = scaled(curves, tau, d_f);
  std::size_t total = 0, used = 0;
  double sum = 0;
  std::vector<double> nx, ny, ndy;
  for (std::size_t c = 0; c < logc.size(); ++c) {
    total += logc[c].x.size();
    for (std::size_t i = 0; i < logc[c].x.size(); ++i) {
      const double x0 = logc[c].x[i];
      nx.clear();
      ny.clear();
      ndy.clear();
      for (std::size_t o = 0; o < logc.size(); ++o) {
        if (o == c || logc[o].x.size() < 2) continue;
        const auto& xs = logc[o].x;
        if (x0 < xs.front() || x0 > xs.back()) continue;
        auto hi = std::upper_bound(xs.begin(), xs.end(), x0);
        std::size_t j = static_cast<std::size_t>(hi - xs.begin());
        if (j == xs.size()) j = xs.size() - 1;  // x0 == last point
        for (std::size_t k : {j - 1, j}) {
          nx.push_back(xs[k]);
          ny.push_back(logc[o].y[k]);
          ndy.push_back(logc[o].dy[k]);
        }
      }
      if (nx.empty()) continue;
      const auto line = local_line(nx, ny, ndy, x0);
      if (!line) continue;
      const double r = logc[c].y[i] - line->value;
      sum += r * r / (logc[c].dy[i] * logc[c].dy[i] + line->variance);
      ++used;
    }
  }
  if (points_used) *points_used = used;
  // Too little overlap says nothing about a collapse: refuse it.
  const std::size_t min_points = std::max<std::size_t>(4, total / 4);
  if (used < min_points) return std::numeric_limits<double>::infinity();
  return sum / static_cast<double>(used);
}

std::optional<CollapseFit> fit_collapse(const std::vector<SizeCurve>& curves,
                                        const CollapseBounds& b) {
  std::size_t sizes = 0;
  for (const auto& c : curves) sizes += c.density.size.size() >= 2 ? 1 : 0;
  if (sizes < 2) return std::nullopt;
  CollapseFit best;
  best.quality = std::numeric_limits<double>::infinity();
  constexpr int kGrid = 13;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      const double tau = b.tau_min + (b.tau_max - b.tau_min) * i / (kGrid - 1);
      const double d_f = b.d_f_min + (b.d_f_max - b.d_f_min) * j / (kGrid - 1);
      const double q = collapse_quality(curves, tau, d_f);
      ++best.evaluations;
      if (q < best.quality) {
        best.quality = q;
        best.tau = tau;
        best.d_f = d_f;
      }
    }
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
