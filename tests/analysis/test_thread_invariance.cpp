// The fast kernels give the same numbers for any thread count: C_pair's
// sums and the coarse-grained fields bit for bit (fixed chunks, fixed
// summation order), the NUFFT spectrum to round-off (the spreading is
// fixed-order; FFTW may pick another algorithm for another thread count).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "analysis/coarse_grain.hpp"
#include "analysis/correlation.hpp"
#include "analysis/options.hpp"
#include "analysis/spectrum.hpp"
#include "synthetic.hpp"

namespace granflow::analysis {
namespace {

template <class F>
auto with_threads(int threads, F&& f) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto result = f();
  omp_set_num_threads(saved);
  return result;
}

template <int D>
void expect_thread_invariant(double L, double offset) {
  const auto s = test::random_snapshot<D>(D == 3 ? 3000 : 1500, L, offset, 5);
  for (int threads : {2, 3}) {
    const auto one = with_threads(1, [&] { return pair_sums(s, L / 2, 0.1); });
    const auto many = with_threads(threads, [&] { return pair_sums(s, L / 2, 0.1); });
    for (std::size_t b = 0; b < one.count.size(); ++b) {
      EXPECT_EQ(one.count[b], many.count[b]) << "bin " << b;
      EXPECT_EQ(one.dot_sum[b], many.dot_sum[b]) << "bin " << b;
      EXPECT_EQ(one.dot2_sum[b], many.dot2_sum[b]) << "bin " << b;
    }
    const auto cg1 = with_threads(1, [&] { return coarse_grain(s, kMeanDiameter, 3 * kMeanDiameter); });
    const auto cgn = with_threads(threads, [&] { return coarse_grain(s, kMeanDiameter, 3 * kMeanDiameter); });
    EXPECT_EQ(cg1.rho, cgn.rho);
    EXPECT_EQ(cg1.omega, cgn.omega);
    const auto k = shell_wavevectors(s.box, shell_count(2 * M_PI / kMeanDiameter, L));
    const auto tol = AnalysisOptions{}.nufft_tolerance;
    const auto p1 = with_threads(1, [&] { return mode_power_fast(s, k, tol); });
    const auto pn = with_threads(threads, [&] { return mode_power_fast(s, k, tol); });
    double scale = 0;
    for (double v : p1) scale = std::max(scale, v);
    for (std::size_t q = 0; q < p1.size(); ++q) EXPECT_NEAR(p1[q], pn[q], 1e-12 * scale) << "wavevector " << q;
  }
}

TEST(ThreadInvariance, Sheared3D) { expect_thread_invariant<3>(16.0, 0.3 * 16.0); }
TEST(ThreadInvariance, Sheared2D) { expect_thread_invariant<2>(30.0, -0.4 * 30.0); }

}  // namespace
}  // namespace granflow::analysis
