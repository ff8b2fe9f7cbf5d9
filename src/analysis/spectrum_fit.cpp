#include "analysis/spectrum_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/fits.hpp"

namespace granflow::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Weighted least-squares misfit of ln e_m against ln A + ln <|k|^p>_m, with
// ln A eliminated (its optimum is the weighted mean residual).
double shell_average_misfit(const PooledShells& s, int first, int last, const std::vector<double>& w, double beta) {
  const double p = beta - (s.dimension - 1);
  double sw = 0, swr = 0, swrr = 0;
  for (int m = first; m <= last; ++m) {
    const double r = std::log(s.e(m)) - std::log(s.mean_k_power(m, p));
    sw += w[m];
    swr += w[m] * r;
    swrr += w[m] * r * r;
  }
  return swrr - swr * swr / sw;
}

double shell_average_exponent(const PooledShells& s, int first, int last, const std::vector<double>& w) {
  // A coarse scan finds the basin, a golden-section search the minimum.
  constexpr double lo = -8, hi = 8, step = 0.05;
  double best = lo, best_f = std::numeric_limits<double>::infinity();
  for (double b = lo; b <= hi; b += step) {
    const double f = shell_average_misfit(s, first, last, w, b);
    if (f < best_f) best_f = f, best = b;
  }
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = best - step, c = best + step;
  double x1 = c - g * (c - a), x2 = a + g * (c - a);
  double f1 = shell_average_misfit(s, first, last, w, x1), f2 = shell_average_misfit(s, first, last, w, x2);
  while (c - a > 1e-10) {
    if (f1 < f2) {
      c = x2, x2 = x1, f2 = f1;
      x1 = c - g * (c - a);
      f1 = shell_average_misfit(s, first, last, w, x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + g * (c - a);
      f2 = shell_average_misfit(s, first, last, w, x2);
    }
  }
  return (a + c) / 2;
}

// ln E = ln S_d + (d-1) ln k + ln e placed at k: the slope of a straight line.
double placed_exponent(const PooledShells& s, int first, int last, bool at_mean_k) {
  std::vector<double> x, y;
  for (int m = first; m <= last; ++m) {
    const double k = at_mean_k ? s.mean_k(m) : (m + 1) * s.dk;
    x.push_back(std::log(k));
    y.push_back(std::log(s.e(m)) + (s.dimension - 1) * std::log(k));
  }
  return fit_line(x, y).slope;
}

}  // namespace

PooledShells::PooledShells(int d, double dk_, int shells)
    : dimension(d),
      dk(dk_),
      e_sum(shells, 0.0),
      count(shells, 0.0),
      k_sum(shells, 0.0),
      bin_count(std::size_t(shells) * kShellBins, 0.0),
      bin_q_sum(std::size_t(shells) * kShellBins, 0.0) {}

void PooledShells::add(const ShellSums& row, double sign) {
  for (int m = 0; m < shells(); ++m) {
    e_sum[m] += sign * row.e_sum[m];
    count[m] += sign * double(row.count[m]);
    k_sum[m] += sign * row.q_sum[m];
  }
  for (std::size_t b = 0; b < bin_count.size(); ++b) {
    bin_count[b] += sign * double(row.bin_count[b]);
    bin_q_sum[b] += sign * row.bin_q_sum[b];
  }
}

double PooledShells::mean_k_power(int m, double p) const {
  double sum = 0;
  for (int b = m * kShellBins; b < (m + 1) * kShellBins; ++b)
    if (bin_count[b] > 0.5) sum += bin_count[b] * std::pow(dk * bin_q_sum[b] / bin_count[b], p);
  return sum / count[m];
}

double spectrum_exponent(const PooledShells& p, SpectrumEstimator how, int first, int last,
                         const std::vector<double>& weights) {
  for (int m = first; m <= last; ++m)
    if (!(p.count[m] > 0.5) || !(p.e(m) > 0) || !std::isfinite(p.e(m))) return kNaN;
  switch (how) {
    case SpectrumEstimator::shell_average:
      return shell_average_exponent(p, first, last, weights);
    case SpectrumEstimator::shell_mean_k:
      return placed_exponent(p, first, last, true);
    case SpectrumEstimator::shell_centre:
      return placed_exponent(p, first, last, false);
  }
  return kNaN;
}

std::vector<double> shell_weights(const std::vector<ShellSums>& rows, const PooledShells& pooled) {
  const int shells = pooled.shells();
  const double n = double(rows.size());
  std::vector<double> w(shells);
  for (int m = 0; m < shells; ++m) {
    double mean = 0, var = 0;
    for (const ShellSums& r : rows) mean += r.e_sum[m] / double(r.count[m]) / n;
    for (const ShellSums& r : rows) var += std::pow(r.e_sum[m] / double(r.count[m]) - mean, 2) / (n - 1);
    // var(ln e_m) of the pooled mean; without a scatter, an exponential
    // |du_hat|^2 per +-k pair: 2 / count.
    const double rel = rows.size() >= 2 ? var / n / (pooled.e(m) * pooled.e(m)) : 0;
    w[m] = rel > 0 && std::isfinite(rel) ? 1 / rel : pooled.count[m] / 2;
  }
  return w;
}

ExponentFit jackknife_exponent(const std::vector<ShellSums>& rows, int dimension, double dk, SpectrumEstimator how,
                               int first, int last, int max_blocks) {
  ExponentFit out;
  out.shells = last - first + 1;
  if (rows.empty()) {
    out.beta = out.standard_error = kNaN;
    return out;
  }
  PooledShells all(dimension, dk, int(rows.front().e_sum.size()));
  for (const ShellSums& r : rows) all.add(r);
  const std::vector<double> w = shell_weights(rows, all);
  out.beta = spectrum_exponent(all, how, first, last, w);
  const std::size_t n = rows.size(), blocks = std::min<std::size_t>(n, std::size_t(max_blocks));
  if (blocks < 2) {
    out.standard_error = kNaN;
    return out;
  }
  std::vector<double> beta(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    PooledShells rest = all;
    for (std::size_t i = n * b / blocks; i < n * (b + 1) / blocks; ++i) rest.add(rows[i], -1);
    beta[b] = spectrum_exponent(rest, how, first, last, w);
  }
  double mean = 0, ss = 0;
  for (double b : beta) mean += b / double(blocks);
  for (double b : beta) ss += (b - mean) * (b - mean);
  out.standard_error = std::sqrt(double(blocks - 1) / double(blocks) * ss);
  return out;
}

std::string estimator_name(SpectrumEstimator how) {
  switch (how) {
    case SpectrumEstimator::shell_average:
      return "fit of the shell-averaged power law";
    case SpectrumEstimator::shell_mean_k:
      return "straight line at each shell's mean |k|";
    case SpectrumEstimator::shell_centre:
      return "straight line at shell centres (the seed's convention)";
  }
  return "";
}

}  // namespace granflow::analysis
