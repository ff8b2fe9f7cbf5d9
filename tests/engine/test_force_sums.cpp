// The contact sums made inside the force pass (issue: sampling at full
// speed) and the harmonic evaluation the minimisers use.
//  - The sums equal an independent per-pair reference (the pre-fusion
//    algorithm: per-particle loop, r by division) to round-off: relative
//    1e-12 of the sum of |terms|, which bounds the reordering of a few
//    thousand additions of doubles (n eps ~ 1e-13) with margin.
//  - Asking for the sums changes no force bit; the sums themselves are the
//    same bits for 1, 2 and 3 threads.
//  - Harmonic: F = -grad U by central differences, and equal to the spring
//    part of the spring-dashpot forces at zero velocity.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "forces.hpp"
#include "packing.hpp"

namespace granflow {
namespace {

struct ThreadCount {
  int saved = omp_get_max_threads();
  ~ThreadCount() { omp_set_num_threads(saved); }
};

template <int D>
struct Fixture {
  Box<D> box;
  Particles<D> p;
  PairList<D> list{0.3, 1.4};
  SpringDashpot law = SpringDashpot::from_restitution(1.0, 0.7);
  double gammadot = 0.02;

  Fixture(int n, double phi, double offset_fraction, std::uint64_t seed) {
    box = Box<D>{box_length_for<D>(n, 1.4, phi), 0.0};
    p = random_mixture<D>(n, 1.4, box, seed);
    std::mt19937_64 g(seed + 1);
    for (auto& v : p.velocity)
      for (int a = 0; a < D; ++a) v[a] = unit_uniform(g) - 0.5;
    list.rebuild(p, box, 0.0);
    box.offset = offset_fraction * box.L;  // shear after the build: images stay, offset moves
  }
};

// Sum of |terms| alongside each sum, for the tolerance.
template <int D>
struct Reference {
  ContactSums<D> sums, magnitude;
};

template <int D>
Reference<D> reference_sums(const Fixture<D>& f) {
  Reference<D> ref;
  const auto shift = image_shift_table(f.box);
  for (std::size_t i = 0; i < f.p.size(); ++i)
    for (std::uint32_t q = f.list.start()[i]; q < f.list.start()[i + 1]; ++q) {
      const std::uint32_t e = f.list.entries()[q], j = PairEntry::index(e);
      const Vec<D> dr = f.p.position[i] - f.p.position[j] - shift[PairEntry::code(e)];
      const double r = std::sqrt(norm2(dr));
      const double zeta = f.p.radius[i] + f.p.radius[j] - r;
      if (!(zeta > 0)) continue;
      const double vn = (dot(f.p.velocity[i] - f.p.velocity[j], dr) + f.gammadot * dr[1] * dr[0]) / r;
      const double el = f.law.stiffness * zeta / r, dm = -f.law.damping * vn / r;
      ref.sums.energy += 0.5 * f.law.stiffness * zeta * zeta;
      ref.magnitude.energy += 0.5 * f.law.stiffness * zeta * zeta;
      ++ref.sums.contacts;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) {
          ref.sums.virial_elastic[a * D + b] += dr[a] * dr[b] * el;
          ref.sums.virial_damping[a * D + b] += dr[a] * dr[b] * dm;
          ref.magnitude.virial_elastic[a * D + b] += std::abs(dr[a] * dr[b] * el);
          ref.magnitude.virial_damping[a * D + b] += std::abs(dr[a] * dr[b] * dm);
        }
    }
  return ref;
}

template <int D>
void expect_near_reference(const ContactSums<D>& s, const Reference<D>& ref) {
  constexpr double rel = 1e-12;
  EXPECT_EQ(s.contacts, ref.sums.contacts);
  EXPECT_NEAR(s.energy, ref.sums.energy, rel * ref.magnitude.energy);
  for (int k = 0; k < D * D; ++k) {
    EXPECT_NEAR(s.virial_elastic[k], ref.sums.virial_elastic[k], rel * ref.magnitude.virial_elastic[k]) << k;
    EXPECT_NEAR(s.virial_damping[k], ref.sums.virial_damping[k], rel * ref.magnitude.virial_damping[k]) << k;
  }
}

template <int D>
void sums_in_force_pass(double phi, double offset_fraction) {
  Fixture<D> f(900, phi, offset_fraction, 3);
  const Reference<D> ref = reference_sums(f);
  ASSERT_GT(ref.sums.contacts, 900) << "the state must be dense for the test to mean something";
  ContactSums<D> fused;
  compute_forces(f.p, f.box, f.list, f.law, f.gammadot, NoFollowUp{}, false, &fused);
  expect_near_reference(fused, ref);
  expect_near_reference(contact_sums(f.p, f.box, f.list, f.law, f.gammadot), ref);
  // The separate pass and the force pass add the same terms in the same order.
  const ContactSums<D> separate = contact_sums(f.p, f.box, f.list, f.law, f.gammadot);
  EXPECT_EQ(separate.energy, fused.energy);
  EXPECT_EQ(separate.virial_elastic, fused.virial_elastic);
  EXPECT_EQ(separate.virial_damping, fused.virial_damping);
}

TEST(ForceSums, FusedSumsMatchReference3D) { sums_in_force_pass<3>(0.64, 0.41); }
TEST(ForceSums, FusedSumsMatchReference2D) { sums_in_force_pass<2>(0.84, -0.37); }

template <int D>
void sums_change_no_force_and_no_thread_count() {
  ThreadCount keep;
  Fixture<D> f(900, D == 3 ? 0.64 : 0.84, 0.23, 7);
  omp_set_num_threads(1);
  compute_forces(f.p, f.box, f.list, f.law, f.gammadot);
  const std::vector<Vec<D>> plain = f.p.force;
  ContactSums<D> one;
  compute_forces(f.p, f.box, f.list, f.law, f.gammadot, NoFollowUp{}, false, &one);
  EXPECT_EQ(f.p.force, plain) << "asking for the sums changed a force";
  for (int threads : {2, 3}) {
    omp_set_num_threads(threads);
    ContactSums<D> s;
    compute_forces(f.p, f.box, f.list, f.law, f.gammadot, NoFollowUp{}, false, &s);
    EXPECT_EQ(f.p.force, plain) << threads << " threads";
    EXPECT_EQ(s.energy, one.energy) << threads << " threads";
    EXPECT_EQ(s.virial_elastic, one.virial_elastic) << threads << " threads";
    EXPECT_EQ(s.virial_damping, one.virial_damping) << threads << " threads";
    EXPECT_EQ(s.contacts, one.contacts) << threads << " threads";
  }
}

TEST(ForceSums, NoForceChangeAndThreadCountInvariant3D) { sums_change_no_force_and_no_thread_count<3>(); }
TEST(ForceSums, NoForceChangeAndThreadCountInvariant2D) { sums_change_no_force_and_no_thread_count<2>(); }

// The force on each particle is the documented sum, bit for bit, at any
// thread count. A law with velocities: from zero, minus the pairs (j, i)
// then plus the pairs (i, j), in stored-pair order (with 3 and 4 threads
// middle slabs both recompute pairs from below and leave pairs to the slab
// above). A velocity-free law: its own pairs (i, j) first, then minus the
// pairs (j, i), each in stored-pair order.
template <int D, class Law>
void forces_follow_the_documented_order(const Law& law) {
  ThreadCount keep;
  Fixture<D> f(900, D == 3 ? 0.64 : 0.84, 0.23, 13);
  compute_forces(f.p, f.box, f.list, law, f.gammadot);  // packs the records
  const ForceScratch& s = f.list.force_scratch();
  const std::int64_t npairs = std::int64_t(f.list.pair_count());
  const PairKernelInput in{
      s.particles.data(), f.list.entries().data(), f.list.first_offsets().data(), 0, npairs, f.box.L, f.box.offset,
      f.gammadot,         s.positions.data()};
  std::vector<std::array<double, 3>> pair(npairs);
  for (std::int64_t b = 0; b < detail::particle_blocks(std::int64_t(f.p.size())); ++b)
    pair_forces_scalar<D, false>(law, detail::block_input(in, f.list, b),
                                 [&](std::int64_t q, std::uint32_t, const double* fq) {
                                   pair[q] = {fq[0], fq[1], fq[2]};
                                 });
  std::vector<Vec<D>> want(f.p.size());
  if constexpr (Law::uses_velocity) {
    for (std::uint32_t i = 0; i < f.p.size(); ++i)
      for (std::uint32_t q = f.list.start()[i]; q < f.list.start()[i + 1]; ++q) {
        const std::uint32_t j = PairEntry::index(f.list.entries()[q]);
        for (int a = 0; a < D; ++a) want[j][a] -= pair[q][a];  // j > i: all of j's terms as partner precede its own
        for (int a = 0; a < D; ++a) want[i][a] += pair[q][a];
      }
  } else {
    for (std::size_t i = 0; i < f.p.size(); ++i) {
      for (std::uint32_t q = f.list.start()[i]; q < f.list.start()[i + 1]; ++q)
        for (int a = 0; a < D; ++a) want[i][a] += pair[q][a];
      for (std::uint32_t r = f.list.reverse_start()[i]; r < f.list.reverse_start()[i + 1]; ++r)
        for (int a = 0; a < D; ++a) want[i][a] -= pair[f.list.reverse_pairs()[r]][a];
    }
  }
  for (int threads : {1, 2, 3, 4}) {
    omp_set_num_threads(threads);
    compute_forces(f.p, f.box, f.list, law, f.gammadot);
    EXPECT_EQ(f.p.force, want) << threads << " threads";
  }
}

TEST(ForceSums, ForcesFollowDocumentedOrder3D) {
  forces_follow_the_documented_order<3>(SpringDashpot::from_restitution(1.0, 0.7));
}
TEST(ForceSums, ForcesFollowDocumentedOrder2D) {
  forces_follow_the_documented_order<2>(SpringDashpot::from_restitution(1.0, 0.7));
}
TEST(ForceSums, HarmonicForcesFollowDocumentedOrder3D) { forces_follow_the_documented_order<3>(Harmonic{1.0}); }
TEST(ForceSums, HarmonicForcesFollowDocumentedOrder2D) { forces_follow_the_documented_order<2>(Harmonic{1.0}); }

// Central differences of U with step h: error O(h^2 k) per component, plus
// round-off eps U / h; h = 1e-6 gives ~1e-10 on forces of order 0.1.
template <int D>
void harmonic_is_minus_gradient() {
  Fixture<D> f(120, D == 3 ? 0.66 : 0.86, 0.1, 11);
  const Harmonic h{1.0};
  ContactSums<D> u0 = energy_and_forces(f.p, f.box, f.list, h);
  const std::vector<Vec<D>> force = f.p.force;
  ASSERT_GT(u0.energy, 0.0);
  const double step = 1e-6;
  double worst = 0;
  for (std::size_t i = 0; i < f.p.size(); i += 7)
    for (int a = 0; a < D; ++a) {
      const double x0 = f.p.position[i][a];
      f.p.position[i][a] = x0 + step;
      const double up = energy_and_forces(f.p, f.box, f.list, h).energy;
      f.p.position[i][a] = x0 - step;
      const double um = energy_and_forces(f.p, f.box, f.list, h).energy;
      f.p.position[i][a] = x0;
      worst = std::max(worst, std::abs(-(up - um) / (2 * step) - force[i][a]));
    }
  EXPECT_LT(worst, 1e-8);
  // The spring part of the spring-dashpot law at rest is the same force.
  for (auto& v : f.p.velocity) v = Vec<D>{};
  compute_forces(f.p, f.box, f.list, f.law, 0.0);
  for (std::size_t i = 0; i < f.p.size(); ++i)
    for (int a = 0; a < D; ++a) EXPECT_NEAR(f.p.force[i][a], force[i][a], 1e-15) << i;
}

TEST(ForceSums, HarmonicForceIsMinusGradient3D) { harmonic_is_minus_gradient<3>(); }
TEST(ForceSums, HarmonicForceIsMinusGradient2D) { harmonic_is_minus_gradient<2>(); }

// Each law packs the records it reads (the spring-dashpot the 64-byte ones
// with velocities, the harmonic law the 32-byte positions), and the debug
// check of compute_forces' records_packed sees a moved particle in them.
template <int D>
void each_law_packs_its_records() {
  Fixture<D> f(300, D == 3 ? 0.64 : 0.84, 0.2, 9);
  const ForceScratch& s = f.list.force_scratch();
  compute_forces(f.p, f.box, f.list, Harmonic{1.0}, 0.0);
  EXPECT_TRUE(s.particles.empty()) << "the harmonic law needs no 64-byte records";
  EXPECT_TRUE(detail::records_match<Harmonic>(f.p, s));
  compute_forces(f.p, f.box, f.list, f.law, f.gammadot);
  EXPECT_TRUE(detail::records_match<SpringDashpot>(f.p, s));
  f.p.velocity[17][D - 1] += 1e-9;
  EXPECT_FALSE(detail::records_match<SpringDashpot>(f.p, s));
  EXPECT_TRUE(detail::records_match<Harmonic>(f.p, s)) << "positions and radii did not move";
  f.p.position[17][0] += 1e-9;
  EXPECT_FALSE(detail::records_match<Harmonic>(f.p, s));
}
TEST(ForceSums, EachLawPacksItsRecords3D) { each_law_packs_its_records<3>(); }
TEST(ForceSums, EachLawPacksItsRecords2D) { each_law_packs_its_records<2>(); }

}  // namespace
}  // namespace granflow
