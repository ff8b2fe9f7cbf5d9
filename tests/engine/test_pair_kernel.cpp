// The vectorised pair kernel against the scalar reference loop. This file
// is built once per CPU target (tests/CMakeLists.txt: native, x86-64-v3,
// x86-64), each with GRANFLOW_EXPECT_KERNEL naming the path it must get.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "forces.hpp"
#include "packing.hpp"

using namespace granflow;

namespace {

// Law: SpringDashpot and HertzSpringDashpot read the 64-byte records,
// Harmonic and Hertz the 32-byte ones.
template <int D, class Law>
void compare_kernels(const Law& law, double phi, double offset_fraction) {
  if (std::string(kKernelPath) == "scalar")
    GTEST_SKIP() << "this build has no SIMD kernel: pair_forces is the scalar loop itself, nothing to compare";
  const std::int64_t n = 600;
  Box<D> box{box_length_for<D>(n, 1.4, phi), 0.0};
  box.offset = offset_fraction * box.L;
  Particles<D> p = random_mixture<D>(n, 1.4, box, 11);
  std::mt19937_64 gen(5);
  for (auto& v : p.velocity)
    for (int a = 0; a < D; ++a) v[a] = unit_uniform(gen) - 0.5;
  PairList<D> list(0.3, 1.4);
  list.rebuild(p, box, 0.0);
  compute_forces(p, box, list, law, 0.01);  // fills the packed records
  ForceScratch& s = list.force_scratch();
  const std::int64_t npairs = std::int64_t(list.pair_count());
  ASSERT_GT(npairs, 8 * 20);
  const PairKernelInput in{
      s.particles.data(), list.entries().data(), list.first_offsets().data(), 0, npairs, box.L, box.offset, 0.01,
      s.positions.data()};
  ASSERT_EQ(s.records_for<Law>().size(), std::size_t(n)) << "the law's records";
  // Each pair's force, and the sums per block of particles, by each path.
  std::vector<double> f(3 * npairs, -1.0), g(3 * npairs, -1.0);
  const auto into = [](std::vector<double>& out) {
    return [&out](std::int64_t q, std::uint32_t, const double* fq) {
      for (int a = 0; a < 3; ++a) out[3 * q + a] = fq[a];
    };
  };
  const std::int64_t blocks = (n + kSumParticles - 1) / kSumParticles;
  std::vector<PairSums> scalar_sums(blocks), simd_sums(blocks);
  for (std::int64_t b = 0; b < blocks; ++b) {
    const PairKernelInput part = detail::block_input(in, list, b);
    pair_forces_scalar<D, true>(law, part, into(g), &scalar_sums[b]);
    pair_forces<D, true>(law, part, into(f), &simd_sums[b]);
  }
  // Block sums: the same terms, added in lanes then across them; a
  // relative 1e-12 bounds that reordering of ~500 additions.
  for (std::size_t b = 0; b < scalar_sums.size(); ++b) {
    EXPECT_EQ(simd_sums[b].contacts, scalar_sums[b].contacts) << "block " << b;
    EXPECT_NEAR(simd_sums[b].energy, scalar_sums[b].energy, 1e-12 * std::abs(scalar_sums[b].energy)) << "block " << b;
    for (int k = 0; k < kSymmetric; ++k) {
      EXPECT_NEAR(simd_sums[b].virial_elastic[k], scalar_sums[b].virial_elastic[k],
                  1e-12 * std::abs(scalar_sums[b].virial_elastic[0]) + 1e-300)
          << "block " << b;
      EXPECT_NEAR(simd_sums[b].virial_damping[k], scalar_sums[b].virial_damping[k],
                  1e-10 * std::abs(scalar_sums[b].virial_elastic[0]) + 1e-300)
          << "block " << b;
    }
  }
  int contacts = 0;
  for (std::int64_t q = 0; q < npairs; ++q) {
    // The same IEEE operations lane by lane (no fused multiply-adds:
    // -ffp-contract=off, and the lane types have none), so the same bits.
    for (int a = 0; a < 3; ++a) EXPECT_EQ(f[3 * q + a], g[3 * q + a]) << "pair " << q << " component " << a;
    contacts += g[3 * q] != 0 || g[3 * q + 1] != 0;
  }
  EXPECT_GT(contacts, npairs / 4) << "the state must have many contacts for the test to mean something";
}

}  // namespace

TEST(PairKernel, VectorisedMatchesScalar3D) {
  compare_kernels<3>(SpringDashpot::from_restitution(1.0, 0.7), 0.64, 0.37);
}
TEST(PairKernel, VectorisedMatchesScalar2D) {
  compare_kernels<2>(SpringDashpot::from_restitution(1.0, 0.7), 0.84, -0.45);
}
TEST(PairKernel, VectorisedMatchesScalarHarmonic3D) { compare_kernels<3>(Harmonic{1.0}, 0.64, 0.37); }
TEST(PairKernel, VectorisedMatchesScalarHarmonic2D) { compare_kernels<2>(Harmonic{1.0}, 0.84, -0.45); }
// The Hertzian law reads the radii of both records (R_eff) and takes a root:
// the same bits by every path too.
TEST(PairKernel, VectorisedMatchesScalarHertz3D) {
  const SpringDashpot lin = SpringDashpot::from_restitution(1.0, 0.7);
  compare_kernels<3>(HertzSpringDashpot{lin.stiffness, lin.damping}, 0.64, 0.37);
}
TEST(PairKernel, VectorisedMatchesScalarHertz2D) {
  const SpringDashpot lin = SpringDashpot::from_restitution(1.0, 0.7);
  compare_kernels<2>(HertzSpringDashpot{lin.stiffness, lin.damping}, 0.84, -0.45);
}
TEST(PairKernel, VectorisedMatchesScalarHertzEnergy3D) { compare_kernels<3>(Hertz{1.0}, 0.64, 0.37); }
TEST(PairKernel, VectorisedMatchesScalarHertzEnergy2D) { compare_kernels<2>(Hertz{1.0}, 0.84, -0.45); }

// The build picked the path its target was meant to get (flags that reach
// the compiler in another order would silently test something else).
TEST(PairKernel, BuildUsesExpectedPath) {
#if defined(GRANFLOW_EXPECT_KERNEL)
  EXPECT_STREQ(kKernelPath, GRANFLOW_EXPECT_KERNEL);
#else
  GTEST_SKIP() << "no expected kernel path given for this build; it uses " << kKernelPath;
#endif
}

namespace {

// compute_forces with this build's path against a direct sum over all
// pairs (minimum image, the law in double): meaningful for every path,
// including the scalar one, which has no other kernel to be compared with.
template <int D>
void compare_with_all_pairs(double phi, double offset_fraction) {
  const std::int64_t n = 400;
  Box<D> box{box_length_for<D>(n, 1.4, phi), 0.0};
  box.offset = offset_fraction * box.L;
  Particles<D> p = random_mixture<D>(n, 1.4, box, 3);
  std::mt19937_64 gen(9);
  for (auto& v : p.velocity)
    for (int a = 0; a < D; ++a) v[a] = unit_uniform(gen) - 0.5;
  PairList<D> list(0.3, 1.4);
  list.rebuild(p, box, 0.0);
  const SpringDashpot law = SpringDashpot::from_restitution(1.0, 0.7);
  compute_forces(p, box, list, law, 0.0);  // gammadot = 0: the relative velocity is v_i - v_j
  int touching = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    double f[3] = {0, 0, 0};
    for (std::int64_t j = 0; j < n; ++j) {
      if (j == i) continue;
      Vec<D> dr;
      for (int a = 0; a < D; ++a) dr[a] = p.position[i][a] - p.position[j][a];
      dr = box.minimum_image(dr);
      const PairGeometry<double> g = pair_geometry(dr[0], dr[1], D == 3 ? dr[D - 1] : 0.0, p.radius[i] + p.radius[j]);
      if (g.zeta <= 0) continue;
      ++touching;
      double dv[3] = {0, 0, 0};
      for (int a = 0; a < D; ++a) dv[a == D - 1 && D == 3 ? 2 : a] = p.velocity[i][a] - p.velocity[j][a];
      const double fr = law.force_over_r(g, normal_velocity(g, dv[0], dv[1], dv[2], 0.0));
      f[0] += g.dx * fr;
      f[1] += g.dy * fr;
      f[2] += g.dz * fr;
    }
    for (int a = 0; a < D; ++a) {
      const double want = f[a == D - 1 && D == 3 ? 2 : a];
      EXPECT_NEAR(p.force[i][a], want, 1e-12 * (1.0 + std::abs(want))) << "particle " << i << " axis " << a;
    }
  }
  EXPECT_GT(touching, n) << "the state must have many contacts for the test to mean something";
}

}  // namespace

TEST(PairKernel, ForcesMatchAllPairs3D) { compare_with_all_pairs<3>(0.64, 0.41); }
TEST(PairKernel, ForcesMatchAllPairs2D) { compare_with_all_pairs<2>(0.84, -0.3); }
