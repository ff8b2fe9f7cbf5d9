#include "avalanche/ccdf_collapse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "avalanche/distributions.hpp"

namespace granflow::avalanche {
namespace {

// One size's CCDF in logs: x = ln Delta E (before the shift), y = ln P.
struct LogCcdf {
  std::vector<double> x, y;
  double n = 0, shift = 0;  // shift = ln L
  double lo() const { return x.front(); }
  double hi() const { return x.back(); }
  // Linear in x between the points; x inside [lo, hi].
  double at(double xv) const {
    const auto it = std::upper_bound(x.begin(), x.end(), xv);
    if (it == x.begin()) return y.front();
    if (it == x.end()) return y.back();
    const auto k = static_cast<std::size_t>(it - x.begin());
    const double t = (xv - x[k - 1]) / (x[k] - x[k - 1]);
    return y[k - 1] + t * (y[k] - y[k - 1]);
  }
};

std::vector<LogCcdf> log_ccdfs(const std::vector<SizeRuns>& sizes, std::size_t min_count) {
  std::vector<LogCcdf> out;
  for (const auto& s : sizes) {
    std::vector<double> all;
    for (const auto& run : s.runs)
      for (double v : run)
        if (v > 0) all.push_back(v);
    const Ccdf c = ccdf(all);
    LogCcdf l;
    l.n = static_cast<double>(all.size());
    l.shift = std::log(s.box_length);
    // The sparse tail (fewer than min_count events above) is left out.
    for (std::size_t k = 0; k < c.value.size(); ++k)
      if (c.probability[k] * l.n >= static_cast<double>(std::max<std::size_t>(min_count, 1))) {
        l.x.push_back(std::log(c.value[k]));
        l.y.push_back(std::log(c.probability[k]));
      }
    if (l.x.size() >= 2) out.push_back(std::move(l));
  }
  return out;
}

double distance(const std::vector<LogCcdf>& curves, double d_f) {
  constexpr int kPoints = 32;
  double sum = 0, weight = 0;
  std::size_t pairs = 0;
  for (std::size_t a = 0; a < curves.size(); ++a)
    for (std::size_t b = a + 1; b < curves.size(); ++b) {
      ++pairs;
      const LogCcdf& A = curves[a];
      const LogCcdf& B = curves[b];
      const double sa = d_f * A.shift, sb = d_f * B.shift;
      const double lo = std::max(A.lo() - sa, B.lo() - sb), hi = std::min(A.hi() - sa, B.hi() - sb);
      const double narrow = std::min(A.hi() - A.lo(), B.hi() - B.lo());
      if (!(hi > lo) || !(narrow > 0)) continue;
      double chi = 0;
      for (int k = 0; k < kPoints; ++k) {
        const double xv = lo + (hi - lo) * (k + 0.5) / kPoints;
        const double ya = A.at(xv + sa), yb = B.at(xv + sb);
        const double var = std::exp(-ya) / A.n + std::exp(-yb) / B.n;
        chi += (ya - yb) * (ya - yb) / var;
      }
      const double w = (hi - lo) / narrow;
      sum += w * chi / kPoints;
      weight += w;
    }
  if (pairs == 0 || weight < 0.5 * static_cast<double>(pairs)) return std::numeric_limits<double>::infinity();
  return sum / weight;
}

std::optional<CcdfFit> fit_curves_ccdf(const std::vector<LogCcdf>& curves, const CollapseBounds& b, int grid) {
  if (curves.size() < 2) return std::nullopt;
  grid = std::max(grid, 2);
  const double step = (b.d_f_max - b.d_f_min) / (grid - 1);
  CcdfFit best{0, std::numeric_limits<double>::infinity()};
  for (int j = 0; j < grid; ++j) {
    const double d_f = b.d_f_min + step * j;
    const double q = distance(curves, d_f);
    if (q < best.distance) best = {d_f, q};
  }
  if (!std::isfinite(best.distance)) return std::nullopt;
  // Golden section on [best - step, best + step]: the grid brackets the
  // minimum to one step; the distance is smooth within it.
  const double g = (std::sqrt(5.0) - 1) / 2;
  double lo = std::max(b.d_f_min, best.d_f - step), hi = std::min(b.d_f_max, best.d_f + step);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = distance(curves, x1), f2 = distance(curves, x2);
  while (hi - lo > 1e-5) {
    if (f1 <= f2) {
      hi = x2, x2 = x1, f2 = f1;
      x1 = hi - g * (hi - lo), f1 = distance(curves, x1);
    } else {
      lo = x1, x1 = x2, f1 = f2;
      x2 = lo + g * (hi - lo), f2 = distance(curves, x2);
    }
  }
  const double x = 0.5 * (lo + hi), f = distance(curves, x);
  if (f < best.distance) best = {x, f};
  return best;
}

}  // namespace

double ccdf_distance(const std::vector<SizeRuns>& sizes, double d_f, std::size_t min_count) {
  return distance(log_ccdfs(sizes, min_count), d_f);
}

std::optional<CcdfFit> fit_ccdf_collapse(const std::vector<SizeRuns>& sizes, const CollapseBounds& bounds,
                                         std::size_t min_count, int grid) {
  return fit_curves_ccdf(log_ccdfs(sizes, min_count), bounds, grid);
}

CcdfBootstrap bootstrap_ccdf_collapse(const std::vector<SizeRuns>& sizes, const CollapseBounds& bounds,
                                      std::size_t min_count, int replicates, std::uint64_t seed, double confidence) {
  if (!(confidence > 0 && confidence < 1)) throw std::invalid_argument("confidence must be in (0, 1)");
  CcdfBootstrap r;
  std::mt19937_64 rng(seed);
  for (int k = 0; k < replicates; ++k) {
    const auto fit = fit_curves_ccdf(log_ccdfs(resample(sizes, rng), min_count), bounds, 20);
    if (!fit) {
      ++r.failures;
      continue;
    }
    r.d_f.push_back(fit->d_f);
  }
  const double tail = (1 - confidence) / 2;
  r.d_f_low = quantile(r.d_f, tail);
  r.d_f_high = quantile(r.d_f, 1 - tail);
  return r;
}

}  // namespace granflow::avalanche
