// Spectrum on the Lees-Edwards reciprocal lattice: a single Fourier mode
// peaks in its shell only (unsheared and sheared), uncorrelated velocities
// give a flat e(k), the NUFFT fast path matches the direct sum to 1e-6.
#include <gtest/gtest.h>

#include "analysis/options.hpp"
#include "analysis/spectrum.hpp"
#include "synthetic.hpp"

namespace granflow::analysis {
namespace {

constexpr double kL = 12.0;
const int kShells = shell_count(2 * M_PI / kMeanDiameter, kL);  // up to 2 pi / d_m

// du_i = cos(k0 . r_i) e_x on a lattice fine enough that no alias reaches
// the shells analysed; returns the shell index the spectrum peaks in.
template <int D>
void expect_single_peak(double offset, const std::array<int, D>& n0, int expected_shell) {
  auto s = test::lattice_snapshot<D>(20, kL, offset);
  Vec<D> k0;
  for (int m = 0; m < D; ++m) k0 += s.box.reciprocal_vector(m) * double(n0[m]);
  // The physical wavenumber of n0 is the one the shells must see.
  ASSERT_EQ(int(std::floor(std::sqrt(norm2(k0)) / (2 * M_PI / kL) + 0.5)), expected_shell);
  for (std::size_t i = 0; i < s.size(); ++i) s.field[i][0] = std::cos(dot(k0, s.position[i]));
  const auto k = shell_wavevectors(s.box, kShells);
  for (bool fast : {false, true}) {
    const auto power = fast ? mode_power_fast(s, k, 1e-10) : mode_power_direct(s, k);
    const ShellSums sums = shell_sums(s, k, power);
    const double peak = sums.e_sum[expected_shell - 1];
    // |du_hat(+-k0)|^2 = (N/2)^2 each.
    const double n = double(s.size());
    EXPECT_NEAR(peak, 2 * 0.5 * n / s.box.volume() * n * n / 4, 1e-8 * peak) << (fast ? "fast" : "direct");
    for (int m = 0; m < kShells; ++m)
      if (m != expected_shell - 1) {  // braces: EXPECT_* is an if/else macro (-Wdangling-else)
        EXPECT_LT(sums.e_sum[m], 1e-12 * peak) << "shell " << m + 1 << (fast ? " fast" : " direct");
      }
  }
}

TEST(Spectrum, SingleModeUnsheared3D) { expect_single_peak<3>(0.0, {4, 4, 0}, 6); }
TEST(Spectrum, SingleModeUnsheared2D) { expect_single_peak<2>(0.0, {4, 4}, 6); }
// With delta = 0.4 L the same lattice index has k = dk (4, 4 - 1.6): shell 5.
TEST(Spectrum, SingleModeSheared3D) { expect_single_peak<3>(0.4 * kL, {4, 4, 1}, 5); }
TEST(Spectrum, SingleModeSheared2D) { expect_single_peak<2>(0.4 * kL, {4, 4}, 5); }
TEST(Spectrum, SingleModeShearedNegativeOffset2D) { expect_single_peak<2>(-0.5 * kL, {3, -3}, 3); }

template <int D>
void expect_flat(std::size_t n, double offset) {
  const auto s = test::random_snapshot<D>(n, kL, offset, 7 + D);
  const auto k = shell_wavevectors(s.box, kShells);
  const ShellSums sums = shell_sums(s, k, mode_power_fast(s, k, 1e-10));
  double u2 = 0;
  for (const auto& u : s.field) u2 += norm2(u);
  // E |du_hat(k)|^2 = sum_i |du_i|^2 for independent positions, k != 0.
  const double expect = 0.5 * double(n) / s.box.volume() * u2;
  double chi2 = 0;
  for (int m = 0; m < kShells; ++m) {
    const double mean = sums.e_sum[m] / double(sums.count[m]);
    // +-k give the same |du_hat|^2: count/2 independent values of D exponentials.
    const double err = expect / std::sqrt(0.5 * double(sums.count[m]) * D);
    EXPECT_NEAR(mean, expect, 5 * err) << "shell " << m + 1;
    chi2 += std::pow((mean - expect) / err, 2);
  }
  EXPECT_LT(chi2 / kShells, 3.0);
}

TEST(Spectrum, UncorrelatedIsFlat3D) { expect_flat<3>(3000, 0.3 * kL); }
TEST(Spectrum, UncorrelatedIsFlat2D) { expect_flat<2>(3000, -0.2 * kL); }

template <int D>
void expect_fast_equals_direct(double offset) {
  auto s = test::random_snapshot<D>(2000, kL, offset, 11);
  // A smooth part as well, so the shells differ by orders of magnitude.
  for (auto& u : s.field) u[0] += 3 * std::sin(2 * M_PI * u[1]);
  const auto k = shell_wavevectors(s.box, kShells);
  const auto direct = mode_power_direct(s, k);
  const auto fast = mode_power_fast(s, k, 1e-10);
  const ShellSums a = shell_sums(s, k, direct), b = shell_sums(s, k, fast);
  for (int m = 0; m < kShells; ++m) {
    EXPECT_EQ(a.count[m], b.count[m]);
    EXPECT_LT(std::abs(a.e_sum[m] - b.e_sum[m]), 1e-6 * a.e_sum[m]) << "shell " << m + 1;
  }
  // Every single wavevector too, relative to its shell's mean.
  for (std::size_t q = 0; q < k.n.size(); ++q) {
    const double shell_mean = a.e_sum[k.shell[q]] / double(a.count[k.shell[q]]) / (0.5 * 2000 / s.box.volume());
    EXPECT_LT(std::abs(direct[q] - fast[q]), 1e-6 * shell_mean) << "wavevector " << q;
  }
}

TEST(Spectrum, FastMatchesDirectUnsheared3D) { expect_fast_equals_direct<3>(0.0); }
TEST(Spectrum, FastMatchesDirectSheared3D) { expect_fast_equals_direct<3>(-0.37 * kL); }
TEST(Spectrum, FastMatchesDirectSheared2D) { expect_fast_equals_direct<2>(0.49 * kL); }

TEST(Spectrum, ShellsCountWavevectorsOfTheShearedLattice) {
  // Brute force: every n in a wide box, |k| from the reciprocal vectors.
  Box<3> box{kL, 0.31 * kL};
  const auto k = shell_wavevectors(box, 6);
  std::vector<int> count(6, 0);
  for (int a = -20; a <= 20; ++a)
    for (int b = -20; b <= 20; ++b)
      for (int c = -20; c <= 20; ++c) {
        const Vec<3> kv = box.reciprocal_vector(0) * a + box.reciprocal_vector(1) * b + box.reciprocal_vector(2) * c;
        const int m = int(std::floor(std::sqrt(norm2(kv)) / (2 * M_PI / kL) + 0.5));
        if (m >= 1 && m <= 6) ++count[m - 1];
      }
  std::vector<int> got(6, 0);
  for (int sh : k.shell) ++got[sh];
  EXPECT_EQ(got, count);
}

}  // namespace
}  // namespace granflow::analysis
