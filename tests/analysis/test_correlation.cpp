// C_pair by cell-list pair counting (against brute force over all images
// in a sheared box, zero for uncorrelated velocities) and C_field as the
// inverse transform of the spectrum.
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

// One Fourier mode whose |k| is a shell centre: the spectrum's inverse
// transform must be sin(k r)/(k r) (3D) or J0(k r) (2D).
template <int D>
void expect_field_is_inverse_spectrum() {
  const double L = 12;
  auto s = test::lattice_snapshot<D>(20, L, 0.0);
  const double k0 = 3 * 2 * M_PI / L;
  for (std::size_t i = 0; i < s.size(); ++i) s.field[i][1] = std::sin(k0 * s.position[i][0]);
  const int shells = shell_count(2 * M_PI / kMeanDiameter, L);
  const auto kv = shell_wavevectors(s.box, shells);
  const ShellSums sums = shell_sums(s, kv, mode_power_fast(s, kv, 1e-10));
  std::vector<double> k, E;
  for (int m = 0; m < shells; ++m) {
    k.push_back((m + 1) * 2 * M_PI / L);
    E.push_back(sums.e_sum[m] / double(sums.count[m]) * (D == 3 ? 4 * M_PI * k[m] * k[m] : 2 * M_PI * k[m]));
  }
  std::vector<double> r;
  for (int b = 0; b < 60; ++b) r.push_back(0.1 * b);
  const auto c = field_correlation(D, k, E, r);
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  for (std::size_t b = 0; b < r.size(); ++b) {
    const double x = k0 * r[b];
    const double want = D == 3 ? (x == 0 ? 1 : std::sin(x) / x) : std::cyl_bessel_j(0.0, x);
    EXPECT_NEAR(c[b], want, 1e-9) << "r = " << r[b];
  }
}

TEST(FieldCorrelation, InverseOfTheSpectrum3D) { expect_field_is_inverse_spectrum<3>(); }
TEST(FieldCorrelation, InverseOfTheSpectrum2D) { expect_field_is_inverse_spectrum<2>(); }

template <int D>
void expect_field_uncorrelated_short() {
  const auto s = test::random_snapshot<D>(3000, 12.0, 0.1 * 12.0, 9);
  const int shells = shell_count(2 * M_PI / kMeanDiameter, 12.0);
  const auto kv = shell_wavevectors(s.box, shells);
  const ShellSums sums = shell_sums(s, kv, mode_power_fast(s, kv, 1e-10));
  std::vector<double> k, E, r;
  for (int m = 0; m < shells; ++m) {
    k.push_back((m + 1) * 2 * M_PI / 12.0);
    E.push_back(sums.e_sum[m] / double(sums.count[m]) * (D == 3 ? 4 * M_PI * k[m] * k[m] : 2 * M_PI * k[m]));
  }
  for (double x = 3 * kMeanDiameter; x < 6; x += 0.1) r.push_back(x);
  for (double v : field_correlation(D, k, E, r)) EXPECT_LT(std::abs(v), D == 3 ? 0.03 : 0.1);
}

TEST(FieldCorrelation, UncorrelatedDecaysWithinAFewDiameters3D) { expect_field_uncorrelated_short<3>(); }
TEST(FieldCorrelation, UncorrelatedDecaysWithinAFewDiameters2D) { expect_field_uncorrelated_short<2>(); }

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
