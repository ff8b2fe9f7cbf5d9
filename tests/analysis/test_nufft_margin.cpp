// The default NUFFT tolerance keeps the fast spectrum well inside the 1e-6
// the analysis promises: at every wavevector up to 2 pi/d_m the fast power
// is within 2.5e-7 (a fourfold margin) of the direct sum, relative to its
// shell's mean, for sheared and unsheared boxes in 2D and 3D; and the error
// falls with the tolerance (about ten times the tolerance, worst case).
#include <gtest/gtest.h>

#include <cstdio>

#include "analysis/options.hpp"
#include "analysis/spectrum.hpp"
#include "synthetic.hpp"

namespace granflow::analysis {
namespace {

constexpr double kL = 12.0;

template <int D>
double worst_relative_error(double offset, double tolerance) {
  auto s = test::random_snapshot<D>(2000, kL, offset, 17);
  for (auto& u : s.field) u[0] += 3 * std::sin(2 * M_PI * u[1]);  // shells orders of magnitude apart
  const auto k = shell_wavevectors(s.box, shell_count(2 * M_PI / kMeanDiameter, kL));
  const auto direct = mode_power_direct(s, k), fast = mode_power_fast(s, k, tolerance);
  std::vector<double> mean(k.shells, 0.0);
  std::vector<int> count(k.shells, 0);
  for (std::size_t q = 0; q < k.n.size(); ++q) {
    mean[k.shell[q]] += direct[q];
    ++count[k.shell[q]];
  }
  double worst = 0;
  for (std::size_t q = 0; q < k.n.size(); ++q)
    worst = std::max(worst, std::abs(direct[q] - fast[q]) / (mean[k.shell[q]] / count[k.shell[q]]));
  return worst;
}

TEST(NufftMargin, DefaultToleranceIsFourfoldInsideTheBound) {
  const double tol = AnalysisOptions{}.nufft_tolerance;
  for (double offset : {0.0, -0.37 * kL, 0.5 * kL}) {
    EXPECT_LT(worst_relative_error<3>(offset, tol), 2.5e-7) << "3D offset " << offset;
    EXPECT_LT(worst_relative_error<2>(offset, tol), 2.5e-7) << "2D offset " << offset;
  }
}

TEST(NufftMargin, ErrorFollowsTheTolerance) {
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    const double e3 = worst_relative_error<3>(0.3 * kL, tol), e2 = worst_relative_error<2>(0.3 * kL, tol);
    std::printf("tolerance %g: worst relative error 3D %.2e, 2D %.2e\n", tol, e3, e2);
    EXPECT_LT(e3, 50 * tol);
    EXPECT_LT(e2, 50 * tol);
  }
}

}  // namespace
}  // namespace granflow::analysis
