// The E(k) exponent estimators on a field whose e(k) is prescribed exactly
// on the reciprocal lattice: particles on a lattice of the sheared cell
// carry du_x = sum_n a_n cos(2 pi n . s + phi_n), so |du_hat(n)|^2 =
// (N a_n / 2)^2 at every wavevector of the shells analysed. With e(k) =
// |k|^(beta - (d-1)), the shell-averaged fit must give beta at any number of
// shells and any offset; the fit at shell centres shows its known bias.
#include <gtest/gtest.h>

#include <complex>
#include <random>
#include <stdexcept>

#include "analysis/pipeline.hpp"
#include "analysis/spectrum_accumulator.hpp"
#include "synthetic.hpp"

namespace granflow::analysis {
namespace {

constexpr double kL = 20;

template <int D>
Snapshot<D> power_law_snapshot(double beta, double offset, int shells, int per_side, std::uint64_t seed) {
  Snapshot<D> s = test::lattice_snapshot<D>(per_side, kL, offset);
  const ShellWavevectors<D> k = shell_wavevectors(s.box, shells);
  for (int a = 0; a < D; ++a)
    if (2 * k.nmax[a] >= per_side) throw std::logic_error("the lattice would alias the shells");
  const double n = double(s.size()), rho = n / s.box.volume(), dk = 2 * M_PI / kL;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0, 2 * M_PI);
  // Roots of unity by lattice index: exp(2 pi I n s) is a product of table entries.
  std::vector<std::array<int, D>> site(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec<D> f = s.box.fractional(s.position[i]);
    for (int a = 0; a < D; ++a) site[i][a] = int(std::lround(f[a] * per_side - 0.25)) % per_side;
  }
  std::vector<std::complex<double>> root(per_side);
  for (int j = 0; j < per_side; ++j) root[j] = std::polar(1.0, 2 * M_PI * j / per_side);
  std::vector<double> du(s.size(), 0.0);
  for (std::size_t q = 0; q < k.n.size(); ++q) {
    // One of each +-n pair carries the mode (the first nonzero index positive).
    int lead = 0;
    for (int a = D - 1; a >= 0; --a)
      if (k.n[q][a] != 0) lead = k.n[q][a];
    if (lead < 0) continue;
    const double e = std::pow(k.q[q] * dk, beta - (D - 1));
    const double amplitude = std::sqrt(8 * e / (rho * n * n));
    const std::complex<double> shift = std::polar(
        1.0, phase(rng) + 2 * M_PI * 0.25 / per_side * (k.n[q][0] + k.n[q][1] + (D == 3 ? k.n[q][D - 1] : 0)));
    for (std::size_t i = 0; i < s.size(); ++i) {
      std::complex<double> p = shift;
      for (int a = 0; a < D; ++a) p *= root[((k.n[q][a] * site[i][a]) % per_side + per_side) % per_side];
      du[i] += amplitude * p.real();
    }
  }
  for (std::size_t i = 0; i < s.size(); ++i) s.field[i][0] = du[i];
  return s;
}

template <int D>
SpectrumResults analyse(const std::vector<Snapshot<D>>& snapshots, int fit_shells) {
  AnalysisOptions o;
  o.parts = {Part::spectrum};
  const double dk = 2 * M_PI / kL;
  o.k_max = 12 * dk;
  o.fit_k_max = fit_shells * dk;
  Pipeline an(o, D, kL, std::int64_t(snapshots.front().size()));
  for (std::size_t i = 0; i < snapshots.size(); ++i)
    an.add(snapshots[i], SnapshotRecord{0, std::int64_t(i), std::int64_t(i), 0, snapshots[i].box.offset});
  an.finish();
  return an.find<SpectrumAccumulator>()->results();
}

template <int D>
void expect_exact_at_any_offset_and_window(double beta, int per_side, double centre_bias_12) {
  for (double offset : {0.0, kL / 4, -kL / 2}) {
    const Snapshot<D> s = power_law_snapshot<D>(beta, offset, 12, per_side, 7);
    for (int shells : {3, 6, 12}) {
      const SpectrumResults r = analyse<D>({s, s}, shells);
      SCOPED_TRACE(testing::Message() << D << "D, offset " << offset << ", " << shells << " shells");
      ASSERT_EQ(r.fit_shells, shells);
      EXPECT_NEAR(r.beta, beta, 0.01) << "the shell-averaged fit";
      EXPECT_NEAR(r.beta, beta, 1e-3);
      // The two placements are biased upward, the centres most.
      EXPECT_GT(r.beta_centre - beta, 0.015);
      EXPECT_GT(r.beta_centre, r.beta_mean_k);
      if (shells == 12 && offset == 0) {
        EXPECT_NEAR(r.beta_centre - beta, centre_bias_12, 0.03);
      }
      // Every window and every local slope sees the same power law.
      ASSERT_FALSE(r.window_beta.empty());
      for (double w : r.window_beta) EXPECT_NEAR(w, beta, 1e-3);
      for (double w : r.local_slope) EXPECT_NEAR(w, beta, 1e-3);
      // The same spectrum twice: the jackknife sees no scatter.
      EXPECT_LT(r.beta_stderr, 1e-6);
      // The table carries each shell's mean |k| (shell 1: 1.26 dk in 3D at zero offset) and count.
      ASSERT_EQ(r.k_mean.size(), r.k.size());
      if (D == 3 && offset == 0) {
        EXPECT_NEAR(r.k_mean[0] / r.k[0], (6 + 12 * std::sqrt(2.0)) / 18, 1e-9);
        EXPECT_EQ(r.k_count[0], 2 * 18);
      }
    }
  }
}

// Issue 11's figures: a pure k^0.5 placed at centres fits as 0.61 over 12 shells; 2D k^-0.4 as -0.33.
TEST(SpectrumExponent, ShellAverageExactIn3D) { expect_exact_at_any_offset_and_window<3>(0.5, 40, 0.11); }
TEST(SpectrumExponent, ShellAverageExactIn2D) { expect_exact_at_any_offset_and_window<2>(-0.4, 40, 0.07); }

// Snapshots whose spectra differ get a nonzero jackknife error of the right size:
// a power law with an amplitude and a slope varying by snapshot.
TEST(SpectrumExponent, JackknifeErrorFollowsTheScatter) {
  std::vector<Snapshot<2>> snapshots;
  std::vector<double> betas;
  for (int i = 0; i < 20; ++i) {
    betas.push_back(-0.4 + 0.05 * ((i * 7) % 5 - 2));
    snapshots.push_back(power_law_snapshot<2>(betas.back(), 0, 12, 40, 3 + i));
  }
  const SpectrumResults r = analyse<2>(snapshots, 6);
  double mean = 0, var = 0;
  for (double b : betas) mean += b / 20;
  for (double b : betas) var += (b - mean) * (b - mean) / 19;
  EXPECT_NEAR(r.beta, mean, 0.02);
  EXPECT_GT(r.beta_stderr, 0.2 * std::sqrt(var / 20));
  EXPECT_LT(r.beta_stderr, 5 * std::sqrt(var / 20));
}

}  // namespace
}  // namespace granflow::analysis
