// The cluster-size fit's lower cut by the Kolmogorov-Smirnov distance: a
// sample drawn from N^-alpha exp(-N/nu) above a cut, with an excess of
// small sizes below it (which no single power law describes), gives a cut
// at or above the true one and the true exponent; a bootstrap over
// snapshots gives errors of the size of the spread of independent samples.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "analysis/cluster_fit.hpp"

namespace granflow::analysis {
namespace {

constexpr std::int64_t kNMax = 4000;

// One snapshot: `n` sizes from the model on [cut, kNMax] plus `small` sizes uniform on [1, cut).
SizeCounts draw(std::mt19937_64& rng, double alpha, double nu, std::int64_t cut, int n, int small) {
  std::vector<double> w(kNMax + 1, 0.0);
  for (std::int64_t k = cut; k <= kNMax; ++k) w[k] = std::pow(double(k), -alpha) * std::exp(-double(k) / nu);
  std::discrete_distribution<std::int64_t> model(w.begin(), w.end());
  std::uniform_int_distribution<std::int64_t> below(1, cut - 1);
  std::map<std::int64_t, std::int64_t> sizes;
  for (int i = 0; i < n; ++i) ++sizes[model(rng)];
  for (int i = 0; i < small; ++i) ++sizes[below(rng)];
  return {sizes.begin(), sizes.end()};
}

std::vector<std::int64_t> pooled(const std::vector<SizeCounts>& snapshots) {
  std::vector<std::int64_t> count(kNMax + 1, 0);
  for (const auto& s : snapshots)
    for (const auto& [size, n] : s) count[size] += n;
  return count;
}

TEST(ClusterFit, KolmogorovSmirnovFindsTheCut) {
  std::mt19937_64 rng(5);
  std::vector<SizeCounts> snapshots;
  for (int i = 0; i < 20; ++i) snapshots.push_back(draw(rng, 1.0, 300, 6, 400, 1500));
  const ClusterFit f = fit_cluster_sizes(pooled(snapshots), kNMax, 0, snapshots, 30);
  EXPECT_TRUE(f.n_min_chosen);
  EXPECT_GE(f.n_min, 5);
  EXPECT_LE(f.n_min, 100);
  EXPECT_NEAR(f.fit.alpha, 1.0, 0.1);
  EXPECT_NEAR(f.fit.nu, 300, 100);
  // A fit from size 1 (the old default) is pulled by the excess of small clusters.
  const ClusterFit from_one = fit_cluster_sizes(pooled(snapshots), kNMax, 1, snapshots, 0);
  EXPECT_GT(std::abs(from_one.fit.alpha - 1.0), 0.15);
  EXPECT_GT(from_one.ks_distance, f.ks_distance);
  // Bootstrap errors against the spread of the exponent over independent samples.
  std::vector<double> alphas;
  for (int j = 0; j < 10; ++j) {
    std::vector<SizeCounts> other;
    for (int i = 0; i < 20; ++i) other.push_back(draw(rng, 1.0, 300, 6, 400, 1500));
    alphas.push_back(fit_cluster_sizes(pooled(other), kNMax, f.n_min, other, 0).fit.alpha);
  }
  double mean = 0, ss = 0;
  for (double a : alphas) mean += a / 10;
  for (double a : alphas) ss += (a - mean) * (a - mean) / 9;
  EXPECT_EQ(f.bootstrap_replicates, 30);
  EXPECT_GT(f.alpha_bootstrap_stderr, 0.4 * std::sqrt(ss));
  EXPECT_LT(f.alpha_bootstrap_stderr, 2.5 * std::sqrt(ss));
}

}  // namespace
}  // namespace granflow::analysis
