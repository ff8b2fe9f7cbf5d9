#include "analysis/cluster_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace granflow::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kMinTailClusters = 50;  // a cut must leave this many to be tried

// Candidate cuts: every size to 10, then steps of 25%, while a cut leaves
// kMinTailClusters clusters of two distinct sizes or more.
std::vector<std::int64_t> candidate_cuts(const std::vector<std::int64_t>& count, std::int64_t n_max) {
  std::vector<std::int64_t> above(n_max + 2, 0), distinct(n_max + 2, 0);
  for (std::int64_t s = n_max; s >= 1; --s) {
    above[s] = above[s + 1] + count[s];
    distinct[s] = distinct[s + 1] + (count[s] > 0);
  }
  std::vector<std::int64_t> cuts;
  for (std::int64_t s = 1; s <= n_max; s = s < 10 ? s + 1 : std::int64_t(std::ceil(double(s) * 1.25))) {
    if (!cuts.empty() && (above[s] < kMinTailClusters || distinct[s] < 2)) break;
    cuts.push_back(s);
  }
  return cuts;
}

double sd(const std::vector<double>& v) {
  if (v.size() < 2) return kNaN;
  double mean = 0, ss = 0;
  for (double x : v) mean += x / double(v.size());
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / double(v.size() - 1));
}

}  // namespace

double ks_distance(const std::vector<std::int64_t>& count, const CutoffPowerLawFit& fit, std::int64_t n_min,
                   std::int64_t n_max) {
  if (!std::isfinite(fit.alpha) || !std::isfinite(fit.nu)) return kNaN;
  double top = -std::numeric_limits<double>::infinity(), z = 0, total = 0;
  for (std::int64_t k = n_min; k <= n_max; ++k) {
    top = std::max(top, -fit.alpha * std::log(double(k)) - double(k) / fit.nu);
    total += double(count[k]);
  }
  for (std::int64_t k = n_min; k <= n_max; ++k)
    z += std::exp(-fit.alpha * std::log(double(k)) - double(k) / fit.nu - top);
  double model = 0, data = 0, worst = 0;
  for (std::int64_t k = n_min; k <= n_max; ++k) {
    model += std::exp(-fit.alpha * std::log(double(k)) - double(k) / fit.nu - top) / z;
    data += double(count[k]) / total;
    worst = std::max(worst, std::abs(model - data));
  }
  return worst;
}

ClusterFit fit_cluster_sizes(const std::vector<std::int64_t>& count, std::int64_t n_max, std::int64_t n_min,
                             const std::vector<SizeCounts>& snapshots, int replicates) {
  ClusterFit out;
  if (n_min > 0) {
    out.n_min = n_min;
    out.fit = fit_cutoff_power_law(count, n_min, n_max);
    out.ks_distance = ks_distance(count, out.fit, n_min, n_max);
  } else {
    out.n_min_chosen = true;
    out.ks_distance = std::numeric_limits<double>::infinity();
    for (std::int64_t cut : candidate_cuts(count, n_max)) {
      const CutoffPowerLawFit f = fit_cutoff_power_law(count, cut, n_max);
      const double ks = ks_distance(count, f, cut, n_max);
      if (ks < out.ks_distance) out.ks_distance = ks, out.n_min = cut, out.fit = f;
    }
    if (!std::isfinite(out.ks_distance)) {  // nothing fitted
      out.n_min = 1;
      out.fit = fit_cutoff_power_law(count, 1, n_max);
      out.ks_distance = kNaN;
    }
  }
  // Bootstrap over snapshots, at the chosen cut; a fixed seed, so reruns agree.
  out.alpha_bootstrap_stderr = out.nu_bootstrap_stderr = kNaN;
  if (snapshots.size() < 2 || replicates < 2 || !std::isfinite(out.fit.alpha)) return out;
  std::mt19937_64 rng(20091);
  std::uniform_int_distribution<std::size_t> pick(0, snapshots.size() - 1);
  std::vector<double> alpha, nu;
  std::vector<std::int64_t> resampled(count.size());
  for (int b = 0; b < replicates; ++b) {
    std::fill(resampled.begin(), resampled.end(), 0);
    for (std::size_t i = 0; i < snapshots.size(); ++i)
      for (const auto& [size, n] : snapshots[pick(rng)]) resampled[size] += n;
    const CutoffPowerLawFit f = fit_cutoff_power_law(resampled, out.n_min, n_max);
    if (std::isfinite(f.alpha) && std::isfinite(f.nu)) alpha.push_back(f.alpha), nu.push_back(f.nu);
  }
  out.bootstrap_replicates = int(alpha.size());
  out.alpha_bootstrap_stderr = sd(alpha);
  out.nu_bootstrap_stderr = sd(nu);
  return out;
}

}  // namespace granflow::analysis
