// Vortex clusters against a brute-force search over periodic images, the
// polar order of parallel and random vectors, and the maximum-likelihood
// fit of N^-alpha exp(-N/nu) on synthetic samples.
#include <gtest/gtest.h>

#include <random>

#include "analysis/clusters.hpp"
#include "analysis/fits.hpp"
#include "synthetic.hpp"

namespace granflow::analysis {
namespace {

template <int D>
void expect_labels_match_brute_force(double offset) {
  constexpr int W = kOmegaComponents<D>;
  const double L = D == 3 ? 6.0 : 9.0;
  const auto s = test::random_snapshot<D>(D == 3 ? 250 : 120, L, offset, 21);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> omega(s.size() * W);
  for (double& v : omega) v = g(rng);
  const double theta = M_PI / 3;
  const Clusters c = vortex_clusters(s, omega, theta);
  // Brute force: adjacency over all 3^d images, then components in index order.
  const std::size_t n = s.size();
  std::vector<std::vector<std::size_t>> adj(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      bool contact = false;
      for (int code = 0; code < (D == 3 ? 27 : 9); ++code) {
        Image<D> im;
        for (int a = 0, q = code; a < D; ++a, q /= 3) im[a] = q % 3 - 1;
        const double r = std::sqrt(norm2(s.position[i] - s.position[j] - s.box.shift(im)));
        contact = contact || r < s.radius[i] + s.radius[j];
      }
      double dot = 0, ni = 0, nj = 0;
      for (int a = 0; a < W; ++a) {
        dot += omega[i * W + a] * omega[j * W + a];
        ni += omega[i * W + a] * omega[i * W + a];
        nj += omega[j * W + a] * omega[j * W + a];
      }
      if (contact && std::acos(std::clamp(dot / std::sqrt(ni * nj), -1.0, 1.0)) < theta) {
        adj[i].push_back(j);
        adj[j].push_back(i);
      }
    }
  std::vector<std::int64_t> label(n, -1);
  std::int64_t next = 0;
  int crossing = 0;  // clusters reaching across a periodic face
  for (std::size_t i = 0; i < n; ++i) {
    if (label[i] >= 0) continue;
    std::vector<std::size_t> stack{i};
    label[i] = next;
    while (!stack.empty()) {
      const std::size_t a = stack.back();
      stack.pop_back();
      for (std::size_t b : adj[a]) {
        if (norm2(s.position[a] - s.position[b]) > L * L / 4) ++crossing;
        if (label[b] < 0) {
          label[b] = next;
          stack.push_back(b);
        }
      }
    }
    ++next;
  }
  EXPECT_EQ(c.label, label);
  EXPECT_GT(crossing, 0) << "the test state has no link across a boundary";
  EXPECT_LT(next, std::int64_t(n)) << "the test state has no cluster";
  std::int64_t total = 0;
  for (auto v : c.size) total += v;
  EXPECT_EQ(total, std::int64_t(n));
}

TEST(Clusters, LabelsMatchBruteForceSheared3D) { expect_labels_match_brute_force<3>(0.41 * 6.0); }
TEST(Clusters, LabelsMatchBruteForceUnsheared3D) { expect_labels_match_brute_force<3>(0.0); }
TEST(Clusters, LabelsMatchBruteForceSheared2D) { expect_labels_match_brute_force<2>(-0.5 * 9.0); }

TEST(PolarOrder, ParallelIsOneRandomIsInverseSqrtN) {
  std::vector<std::int64_t> all;
  const int n = 10000;
  for (int i = 0; i < n; ++i) all.push_back(i);
  std::vector<double> par3(3 * n), rnd3(3 * n), par1(n), rnd1(n);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < n; ++i) {
    const double scale = 0.1 + i % 7;
    par3[3 * i] = scale, par3[3 * i + 1] = -2 * scale, par3[3 * i + 2] = 0.5 * scale;
    for (int a = 0; a < 3; ++a) rnd3[3 * i + a] = g(rng);
    par1[i] = scale;
    rnd1[i] = g(rng);
  }
  EXPECT_NEAR(polar_order(par3, 3, all), 1.0, 1e-12);
  EXPECT_NEAR(polar_order(par1, 1, all), 1.0, 1e-12);
  for (const auto* v : {&rnd3, &rnd1}) {
    const double psi = polar_order(*v, v == &rnd3 ? 3 : 1, all);
    EXPECT_GT(psi, 0.2 / std::sqrt(n));
    EXPECT_LT(psi, 3.0 / std::sqrt(n));
  }
}

// Samples of P(N) ~ N^-alpha exp(-N/nu) on 1..n_max by inverting the CDF.
std::vector<std::int64_t> sample_sizes(double alpha, double nu, std::int64_t n_max, int samples, std::uint64_t seed) {
  std::vector<double> cdf(n_max + 1, 0.0);
  for (std::int64_t k = 1; k <= n_max; ++k) cdf[k] = cdf[k - 1] + std::pow(double(k), -alpha) * std::exp(-k / nu);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, cdf.back());
  std::vector<std::int64_t> count(n_max + 1, 0);
  for (int s = 0; s < samples; ++s) ++count[std::upper_bound(cdf.begin(), cdf.end(), u(rng)) - cdf.begin()];
  return count;
}

TEST(CutoffPowerLaw, MaximumLikelihoodRecoversParameters) {
  for (const auto& [alpha, nu] : {std::pair{1.0, 30.0}, std::pair{1.5, 300.0}, std::pair{0.5, 8.0}}) {
    const auto count = sample_sizes(alpha, nu, 4000, 20000, 17);
    const CutoffPowerLawFit f = fit_cutoff_power_law(count, 1, 4000);
    EXPECT_TRUE(f.converged);
    EXPECT_NEAR(f.alpha, alpha, 4 * f.alpha_stderr) << alpha << " " << nu;
    EXPECT_NEAR(f.nu, nu, 4 * f.nu_stderr) << alpha << " " << nu;
    EXPECT_LT(f.alpha_stderr, 0.05);
    EXPECT_LT(f.nu_stderr, 0.2 * nu);
  }
}

TEST(CutoffPowerLaw, ErrorsMatchTheScatterOfRepeatedFits) {
  // The observed-information error must describe the spread of fits to
  // independent samples (within the sampling error of 40 fits).
  std::vector<double> alphas;
  double reported = 0;
  for (int r = 0; r < 40; ++r) {
    const CutoffPowerLawFit f = fit_cutoff_power_law(sample_sizes(1.0, 30.0, 2000, 3000, 100 + r), 1, 2000);
    alphas.push_back(f.alpha);
    reported += f.alpha_stderr / 40;
  }
  double mean = 0, var = 0;
  for (double a : alphas) mean += a / 40;
  for (double a : alphas) var += (a - mean) * (a - mean) / 39;
  EXPECT_NEAR(std::sqrt(var), reported, 0.35 * reported);
}

}  // namespace
}  // namespace granflow::analysis
