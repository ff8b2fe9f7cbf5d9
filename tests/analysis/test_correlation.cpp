// C_pair by cell-list pair counting (against brute force over all images
// in a sheared box, zero for uncorrelated velocities), the density-weighted
// C(r) and C_field as the inverse transform of the spectrum.
#include <gtest/gtest.h>

#include "analysis/correlation.hpp"
#include "analysis/options.hpp"
#include "analysis/spectrum.hpp"
#include "synthetic.hpp"

namespace granflow::analysis {
namespace {

template <int D>
void expect_counts_match_brute_force(double L, double offset, double r_max) {
  const auto s = test::random_snapshot<D>(150, L, offset, 3);
  const double dr = 0.25;
  const PairSums p = pair_sums(s, r_max, dr);
  std::vector<std::int64_t> count(p.count.size(), 0);
  std::vector<double> dots(p.count.size(), 0.0);
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i; j < s.size(); ++j)
      for (int code = 0; code < (D == 3 ? 125 : 25); ++code) {
        Image<D> n;
        for (int a = 0, c = code; a < D; ++a, c /= 5) n[a] = c % 5 - 2;
        if (i == j && n == Image<D>{}) continue;
        if (i == j && code > (D == 3 ? 62 : 12)) continue;  // a self image and its mirror: once
        const double r = std::sqrt(norm2(s.position[i] - s.position[j] - s.box.shift(n)));
        if (r < r_max) {
          ++count[int(r / dr)];
          dots[int(r / dr)] += dot(s.field[i], s.field[j]);
        }
      }
  EXPECT_EQ(p.count, count);
  for (std::size_t b = 0; b < dots.size(); ++b) EXPECT_NEAR(p.dot_sum[b], dots[b], 1e-9 * (1 + std::abs(dots[b])));
}

TEST(PairCorrelation, CountsMatchBruteForceSheared3D) { expect_counts_match_brute_force<3>(5.0, 0.45 * 5.0, 2.5); }
TEST(PairCorrelation, CountsMatchBruteForceSheared2D) { expect_counts_match_brute_force<2>(5.0, -0.5 * 5.0, 2.5); }
// A reach beyond the face distance: several images of one pair count.
TEST(PairCorrelation, CountsMatchBruteForceLongReach3D) { expect_counts_match_brute_force<3>(4.0, 0.3 * 4.0, 3.9); }

template <int D>
void expect_uncorrelated_zero() {
  const auto s = test::random_snapshot<D>(3000, 14.0, 0.2 * 14.0, 5);
  const PairSums p = pair_sums(s, 7.0, 0.25);
  const auto c = pair_correlation(p), e = pair_correlation_stderr(p);
  int tested = 0, beyond3 = 0;
  for (std::size_t b = 0; b < c.size(); ++b) {
    if (p.count[b] < 50) continue;
    ++tested;
    EXPECT_LT(std::abs(c[b]), 5 * e[b]) << "bin " << b;
    beyond3 += std::abs(c[b]) > 3 * e[b];
  }
  EXPECT_GT(tested, 20);
  EXPECT_LE(beyond3, 2);
}

TEST(PairCorrelation, UncorrelatedIsZero3D) { expect_uncorrelated_zero<3>(); }
TEST(PairCorrelation, UncorrelatedIsZero2D) { expect_uncorrelated_zero<2>(); }

// The spectrum of one snapshot as C_field takes it (shell means |k|, |du_hat|^2, counts).
template <int D>
ShellPower shell_power(const Snapshot<D>& s) {
  const int shells = shell_count(2 * M_PI / kMeanDiameter, s.box.L);
  const auto kv = shell_wavevectors(s.box, shells);
  const ShellSums sums = shell_sums(s, kv, mode_power_fast(s, kv, 1e-10));
  ShellPower p;
  p.particles = double(s.size());
  p.volume = s.box.volume();
  for (const auto& u : s.field) p.mean_u2 += norm2(u) / p.particles;
  const double rho = p.particles / p.volume;
  for (int m = 0; m < shells; ++m) {
    p.k.push_back(2 * M_PI / s.box.L * sums.q_sum[m] / double(sums.count[m]));
    p.mode_power.push_back(2 * sums.e_sum[m] / double(sums.count[m]) / rho);
    p.modes.push_back(double(sums.count[m]));
  }
  return p;
}

// One Fourier mode du_y = sin(k0 x) on uncorrelated positions (g = 1): the
// density-weighted C(r) and C_field (without its self term) both follow
// the isotropic average of cos(k0 . r): sin(k0 r)/(k0 r) in 3D, J0(k0 r) in 2D.
template <int D>
void expect_one_mode_in_both_forms(std::size_t n) {
  const double L = 12;
  auto s = test::random_snapshot<D>(n, L, 0.5 * L, 11);  // k0 * offset = 2 pi: the mode is periodic
  const double k0 = 2 * 2 * M_PI / L;
  for (std::size_t i = 0; i < s.size(); ++i) s.field[i] = Vec<D>{}, s.field[i][1] = std::sin(k0 * s.position[i][0]);
  const double dr = 0.2, rho = double(n) / s.box.volume();
  const PairSums p = pair_sums(s, 5.0, dr);
  const auto c = density_weighted_correlation(p, D, rho, dr), e = density_weighted_correlation_stderr(p, D, rho, dr);
  std::vector<double> r;
  for (std::size_t b = 0; b < c.size(); ++b) r.push_back((b + 0.5) * dr);
  const auto field = field_correlation(D, shell_power(s), r);
  for (std::size_t b = 2; b < c.size(); ++b) {
    const double x = k0 * r[b], want = D == 3 ? std::sin(x) / x : std::cyl_bessel_j(0.0, x);
    EXPECT_NEAR(c[b], want, 5 * e[b] + 0.02) << "C at r = " << r[b];
    EXPECT_NEAR(field[b], want, 0.08) << "C_field at r = " << r[b];
  }
}

TEST(FieldCorrelation, OneModeInBothForms3D) { expect_one_mode_in_both_forms<3>(6000); }
TEST(FieldCorrelation, OneModeInBothForms2D) { expect_one_mode_in_both_forms<2>(3000); }

// Uncorrelated velocities: without the self term, C_field is zero at every
// r beyond a diameter (with it, the flat spectrum rang at the k cut).
template <int D>
void expect_field_uncorrelated_zero() {
  const auto s = test::random_snapshot<D>(3000, 12.0, 0.1 * 12.0, 9);
  std::vector<double> r;
  for (double x = kMeanDiameter; x < 6; x += 0.1) r.push_back(x);
  for (double v : field_correlation(D, shell_power(s), r)) EXPECT_LT(std::abs(v), D == 3 ? 0.03 : 0.05);
}

TEST(FieldCorrelation, UncorrelatedIsZero3D) { expect_field_uncorrelated_zero<3>(); }
TEST(FieldCorrelation, UncorrelatedIsZero2D) { expect_field_uncorrelated_zero<2>(); }

// The weighted tail fit recovers the length, stops where C falls below
// two standard errors and reports that window.
TEST(TailFit, WeightedStopsAtTwoStandardErrors) {
  std::vector<double> r, c, e;
  for (int b = 0; b < 60; ++b) {
    r.push_back(0.1 * b);
    c.push_back(2 * std::exp(-r.back() / 0.7));
    e.push_back(0.004);
  }
  const TailFit f = fit_weighted_exponential_tail(r, c, e, 1.0, 10.0);
  EXPECT_NEAR(f.xi, 0.7, 1e-9);
  EXPECT_NEAR(f.r_min, 1.0, 1e-12);
  // 2 exp(-r / 0.7) > 0.008 up to r < 0.7 ln 250 = 3.865
  EXPECT_NEAR(f.r_max, 3.8, 1e-9);
  EXPECT_GT(f.xi_stderr, 0);
}

TEST(TailFit, RecoversTheLength) {
  std::vector<double> r, c;
  for (int b = 0; b < 40; ++b) {
    r.push_back(0.1 * b);
    c.push_back(2 * std::exp(-r.back() / 0.7));
  }
  const TailFit f = fit_exponential_tail(r, c, 1.0, 3.0);
  EXPECT_NEAR(f.xi, 0.7, 1e-12);
  EXPECT_GE(f.points, 20);
}

}  // namespace
}  // namespace granflow::analysis
