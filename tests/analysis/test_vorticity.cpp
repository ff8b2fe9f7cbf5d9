// Coarse-grained vorticity of a periodic shear wave u = A sin(2 pi y / L) e_x
// on a fine lattice against the Gaussian-smoothed analytic value
// omega_z = -A k exp(-k^2 w^2 / 4) cos(k y).
#include <gtest/gtest.h>

#include "analysis/coarse_grain.hpp"
#include "analysis/options.hpp"
#include "synthetic.hpp"

namespace granflow::analysis {
namespace {

template <int D>
void expect_shear_wave(int per_side, double offset) {
  const double L = 12, A = 0.3, k = 2 * M_PI / L, w = kMeanDiameter;
  auto s = test::lattice_snapshot<D>(per_side, L, offset);
  for (std::size_t i = 0; i < s.size(); ++i) s.field[i][0] = A * std::sin(k * s.position[i][1]);
  // A cut of 4 w leaves out e^-16 of the kernel.
  const CoarseFields<D> f = coarse_grain(s, w, 4 * w);
  constexpr int W = kOmegaComponents<D>;
  const double amp = A * k * std::exp(-k * k * w * w / 4);
  double worst = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double want = -amp * std::cos(k * s.position[i][1]);
    worst = std::max(worst, std::abs(f.omega[i * W + W - 1] - want));
    if constexpr (D == 3) {
      EXPECT_NEAR(f.omega[i * W + 0], 0.0, 1e-6 * amp);
      EXPECT_NEAR(f.omega[i * W + 1], 0.0, 1e-6 * amp);
    }
    EXPECT_NEAR(f.du[i][0], A * std::exp(-k * k * w * w / 4) * std::sin(k * s.position[i][1]), 1e-5 * A);
  }
  EXPECT_LT(worst, 1e-5 * amp);
}

// The lattice of the sheared cell stays periodic along the sheared a2, and
// the wave is periodic in y with the offset: any offset must work.
TEST(CoarseGrain, ShearWaveVorticity3D) { expect_shear_wave<3>(20, 0.0); }
TEST(CoarseGrain, ShearWaveVorticitySheared3D) { expect_shear_wave<3>(20, 0.45 * 12); }
TEST(CoarseGrain, ShearWaveVorticity2D) { expect_shear_wave<2>(48, 0.0); }
TEST(CoarseGrain, ShearWaveVorticitySheared2D) { expect_shear_wave<2>(48, -0.25 * 12); }

TEST(CoarseGrain, UniformFieldHasNoVorticity2D) {
  auto s = test::random_snapshot<2>(800, 10.0, 0.3, 4);
  for (auto& u : s.field) u = Vec<2>{{1.5, -0.5}};
  const CoarseFields<2> f = coarse_grain(s, kMeanDiameter, 3 * kMeanDiameter);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(f.omega[i], 0.0, 1e-12);
    EXPECT_NEAR(f.du[i][0], 1.5, 1e-12);
    EXPECT_GE(f.rho[i], 1.0);  // the particle itself
  }
}

}  // namespace
}  // namespace granflow::analysis
