// Physics tests of the state observables (docs/physics.md section 4): the
// pressure tensor (kinetic, elastic, damping parts) against a brute-force sum
// over all pairs and lattice images in a sheared state, pressure, shear
// stress, energies, the coordination number, and the rattler-free
// coordination of hand-made configurations. Also the reciprocal lattice of
// the sheared cell (the k-vectors of section 5).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "dynamics/md_system.hpp"
#include "forces.hpp"
#include "neighbours.hpp"
#include "observables.hpp"
#include "packing.hpp"
#include "particles.hpp"
#include "tests/support/single_thread.hpp"

namespace granflow {
namespace {

// Brute-force observables from the definitions: every pair i < j and every
// lattice image n in {-1, 0, 1}^d of j (positions must lie in the cell, so
// any contact is among these images). The relative velocity is built from
// true velocities u = du + gammadot y e_x, the image at r_j + shift(n)
// streaming at u_j + gammadot n_y L e_x.
template <int D>
struct BruteForce {
  std::vector<double> kinetic, elastic, damping, total;
  double potential = 0, kinetic_energy = 0;
  std::int64_t contacts = 0;
  double scale = 0;  // sum of |terms| / V, for round-off tolerances
};

template <int D>
BruteForce<D> brute_force(const Particles<D>& p, const Box<D>& box, const SpringDashpot& law, double gd) {
  BruteForce<D> b;
  b.kinetic.assign(D * D, 0.0);
  b.elastic.assign(D * D, 0.0);
  b.damping.assign(D * D, 0.0);
  const double V = box.volume();
  for (const auto& v : p.velocity) {
    b.kinetic_energy += 0.5 * p.mass * norm2(v);
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < D; ++c) {
        b.kinetic[a * D + c] += p.mass * v[a] * v[c] / V;
        b.scale += std::abs(p.mass * v[a] * v[c]) / V;
      }
  }
  const int images = D == 3 ? 27 : 9;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      for (int code = 0; code < images; ++code) {
        Image<D> n;
        int c = code;
        for (int a = 0; a < D; ++a) {
          n[a] = c % 3 - 1;
          c /= 3;
        }
        const Vec<D> rj = p.position[j] + box.shift(n);
        const Vec<D> dr = p.position[i] - rj;
        const double r = std::sqrt(norm2(dr));
        const double zeta = p.radius[i] + p.radius[j] - r;
        if (zeta <= 0) continue;
        const Vec<D> nn = dr * (1.0 / r);
        Vec<D> ui = p.velocity[i], uj = p.velocity[j];
        ui[0] += gd * p.position[i][1];
        uj[0] += gd * rj[1];  // = gd (y_j + n_y L): the image's streaming velocity
        const double vn = dot(ui - uj, nn);
        const Vec<D> fel = (law.stiffness * zeta) * nn;
        const Vec<D> fd = (-law.damping * vn) * nn;
        b.potential += 0.5 * law.stiffness * zeta * zeta;
        ++b.contacts;
        for (int a = 0; a < D; ++a)
          for (int e = 0; e < D; ++e) {
            b.elastic[a * D + e] += dr[a] * fel[e] / V;
            b.damping[a * D + e] += dr[a] * fd[e] / V;
            b.scale += (std::abs(dr[a] * fel[e]) + std::abs(dr[a] * fd[e])) / V;
          }
      }
  b.total.resize(D * D);
  for (int k = 0; k < D * D; ++k) b.total[k] = b.kinetic[k] + b.elastic[k] + b.damping[k];
  return b;
}

// Compares make_observables with the brute force. Tolerance: both sum the
// same O(N z) terms in different orders, so they agree to ~eps times the sum
// of the magnitudes of the terms (times a modest factor for the number of
// additions); 1e-13 * scale is ~500 eps * scale. A pair counted twice (the
// double-sum convention), a missing image, a missing kinetic term or the
// wrong relative velocity give errors of the size of the terms themselves.
// Contacts are counted exactly.
template <int D>
void expect_matches(const StateObservables& o, const BruteForce<D>& b, std::size_t n) {
  const double tol = 1e-13 * b.scale;
  ASSERT_EQ(o.pressure_tensor.size(), std::size_t(D * D));
  for (int k = 0; k < D * D; ++k) {
    EXPECT_NEAR(o.pressure_tensor_kinetic[k], b.kinetic[k], tol) << "kinetic " << k;
    EXPECT_NEAR(o.pressure_tensor_elastic[k], b.elastic[k], tol) << "elastic " << k;
    EXPECT_NEAR(o.pressure_tensor_damping[k], b.damping[k], tol) << "damping " << k;
    EXPECT_NEAR(o.pressure_tensor[k], b.total[k], tol) << "total " << k;
  }
  double tr = 0;
  for (int a = 0; a < D; ++a) tr += b.total[a * D + a];
  EXPECT_NEAR(o.pressure, tr / D, tol);
  EXPECT_NEAR(o.shear_stress, -0.5 * (b.total[0 * D + 1] + b.total[1 * D + 0]), tol);
  EXPECT_NEAR(o.potential_energy, b.potential, 1e-13 * std::max(1.0, b.potential));
  EXPECT_NEAR(o.kinetic_energy, b.kinetic_energy, 1e-13 * std::max(1.0, b.kinetic_energy));
  // Z = 2 N_c / N: an exact ratio of integers (same division both sides).
  EXPECT_EQ(o.coordination, 2.0 * double(b.contacts) / double(n));
  EXPECT_GT(b.contacts, std::int64_t(n)) << "the state should be dense";
}

// A sheared random state, built by hand: random mixture at volume fraction
// phi, offset near L/2 (0.47 L), random peculiar velocities, shear rate
// gammadot = 0.2, eta = 0.5 (so the dashpot part is not small), positions
// wrapped and sorted by the pair-list rebuild.
template <int D>
void check_pressure_tensor_random_state(double phi, std::uint64_t seed) {
  const int n = 48;
  Box<D> box;
  box.L = box_length_for<D>(n, 1.4, phi);
  box.offset = 0.47 * box.L;
  Particles<D> p = random_mixture<D>(n, 1.4, box, seed);
  std::mt19937_64 g(seed + 5);
  for (auto& v : p.velocity)
    for (int a = 0; a < D; ++a) v[a] = unit_uniform(g) - 0.5;
  const SpringDashpot law{1.0, 0.5};
  const double gd = 0.2;
  PairList<D> list(0.3, 1.4);
  list.rebuild(p, box, 0.0);
  ASSERT_NEAR(box.offset, 0.47 * box.L, 1e-12) << "an offset in [-L/2, L/2) is kept by the fold";
  const StateObservables o = make_observables(p, box, list, contact_sums(p, box, list, law, gd));
  const BruteForce<D> b = brute_force(p, box, law, gd);
  expect_matches(o, b, p.size());
  // All three parts are present in this state (else the split is not tested).
  double kin = 0, el = 0, damp = 0;
  for (int k = 0; k < D * D; ++k) {
    kin += std::abs(b.kinetic[k]);
    el += std::abs(b.elastic[k]);
    damp += std::abs(b.damping[k]);
  }
  EXPECT_GT(kin, 1e-3 * el);
  EXPECT_GT(damp, 1e-3 * el);
}

TEST(Observables, PressureTensorMatchesBruteForceInShearedState2D) { check_pressure_tensor_random_state<2>(0.85, 31); }
TEST(Observables, PressureTensorMatchesBruteForceInShearedState3D) { check_pressure_tensor_random_state<3>(0.64, 32); }

// The same through MdSystem after a sheared SLLOD run (150 steps at
// gammadot = 0.05, strain ~0.34, from an initial offset 0.4 L): between
// pair-list builds the positions are not wrapped and the offset is
// continuous, so the brute force works on a copy wrapped into the cell of
// the folded offset (the same lattice). observe() uses the full-step
// velocities and the run's shear rate. Tolerance as above.
template <int D>
void check_pressure_tensor_after_run(double phi, std::uint64_t seed) {
  const int n = 48;
  Box<D> box;
  box.L = box_length_for<D>(n, 1.4, phi);
  box.offset = 0.4 * box.L;
  Particles<D> p = random_mixture<D>(n, 1.4, box, seed);
  std::mt19937_64 g(seed + 5);
  for (auto& v : p.velocity)
    for (int a = 0; a < D; ++a) v[a] = 0.4 * (unit_uniform(g) - 0.5);
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.7);
  par.dt = par.law.collision_time() / 50;
  par.gammadot = 0.05;
  dynamics::MdSystem<D> s(p, box, par);
  s.start();
  for (int k = 0; k < 150; ++k) s.advance(false);
  const StateObservables o = s.observe();
  Particles<D> q = s.particles();
  Box<D> folded = s.box();
  folded.offset = folded.wrapped_offset();
  for (auto& r : q.position) r = folded.wrap(r);
  expect_matches(o, brute_force(q, folded, par.law, par.gammadot), q.size());
}

TEST(Observables, PressureTensorMatchesBruteForceAfterShearedRun2D) { check_pressure_tensor_after_run<2>(0.86, 41); }
TEST(Observables, PressureTensorMatchesBruteForceAfterShearedRun3D) { check_pressure_tensor_after_run<3>(0.66, 42); }

// Hand-made contact network for the rattler analysis, in d = 2 or 3:
//  - a core of d + 2 large particles (R = 0.7) on a line along x with
//    spacing s (0.4 in 2D, 0.3 in 3D): every pair is closer than 1.4, so the
//    core is a complete graph, each member with exactly d + 1 contacts (the
//    threshold: kept, since rattlers have FEWER than d + 1);
//  - E (R = 0.5) on the line 0.5 before the first core particle: it touches
//    exactly d core particles (at 0.5, 0.5 + s, ...; the next is at
//    >= 1.3 > 1.2) and F, so d + 1 contacts;
//  - F (R = 0.5) 0.9 before E: touches only E (1.4 > 1.2 from the core);
//  - G (R = 0.5) far away: no contacts.
// Pass 1 removes G (0 contacts) and F (1); then E has d and goes in pass 2;
// the core survives: Z_no_rattlers = 2 C(d+2, 2) / (d + 2) = d + 1 exactly.
// (A single pass would keep E: 2 (C + d) / (d + 3) = 3.2 in 2D, 4.33 in 3D;
// removing at <= d + 1 would remove everything.)
// Z = 2 (C(d+2, 2) + d + 1) / (d + 5): 18/7 in 2D, 28/8 in 3D.
// Exact comparisons: ratios of small integers, computed the same way.
template <int D>
void check_rattlers() {
  const double L = 12.0, s = D == 2 ? 0.4 : 0.3;
  const int core = D + 2;
  Particles<D> p;
  p.resize(core + 3);
  Vec<D> c;
  for (int a = 0; a < D; ++a) c[a] = 5.0;
  for (int k = 0; k < core; ++k) {
    p.position[k] = c;
    p.position[k][0] += k * s;
    p.radius[k] = 0.7;
  }
  p.position[core] = c;
  p.position[core][0] -= 0.5;  // E
  p.radius[core] = 0.5;
  p.position[core + 1] = c;
  p.position[core + 1][0] -= 1.4;  // F
  p.radius[core + 1] = 0.5;
  for (int a = 0; a < D; ++a) p.position[core + 2][a] = 10.5;  // G
  p.radius[core + 2] = 0.5;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.tag[i] = std::int64_t(i);
    p.species[i] = p.radius[i] > 0.6 ? 1 : 0;
  }
  Box<D> box{L, 0.0};
  PairList<D> list(0.3, 1.4);
  list.build(p, box, 0.0);
  const ContactSums<D> sums = contact_sums(p, box, list, SpringDashpot{1.0, 0.0}, 0.0);
  const std::int64_t core_pairs = core * (core - 1) / 2;
  ASSERT_EQ(sums.contacts, core_pairs + D + 1);
  const StateObservables o = make_observables(p, box, list, sums);
  EXPECT_EQ(o.coordination, 2.0 * double(core_pairs + D + 1) / double(p.size()));
  EXPECT_EQ(o.coordination_no_rattlers, double(D + 1));
}

TEST(Observables, CoordinationWithoutRattlersIsIterative2D) { check_rattlers<2>(); }
TEST(Observables, CoordinationWithoutRattlersIsIterative3D) { check_rattlers<3>(); }

// Only rattlers (one touching pair and a free particle): nothing survives,
// Z_no_rattlers = 0, while Z = 2 * 1 / 3. Exact.
TEST(Observables, OnlyRattlersGiveZeroCoordination) {
  Particles<2> p;
  p.resize(3);
  p.position = {Vec<2>{{3.0, 3.0}}, Vec<2>{{4.0, 3.0}}, Vec<2>{{7.0, 7.0}}};
  p.radius = {0.5, 0.7, 0.5};
  p.species = {0, 1, 0};
  p.tag = {0, 1, 2};
  Box<2> box{10.0, 0.0};
  PairList<2> list(0.3, 1.4);
  list.build(p, box, 0.0);
  const ContactSums<2> sums = contact_sums(p, box, list, SpringDashpot{1.0, 0.0}, 0.0);
  ASSERT_EQ(sums.contacts, 1);
  const StateObservables o = make_observables(p, box, list, sums);
  EXPECT_EQ(o.coordination, 2.0 / 3.0);
  EXPECT_EQ(o.coordination_no_rattlers, 0.0);
}

// Reciprocal lattice of the sheared cell (docs/physics.md section 5: k . a_m =
// 2 pi n_m for the lattice vectors a_1 = (L,0,0), a_2 = (delta,L,0),
// a_3 = (0,0,L)): a_m . b_n = 2 pi delta_mn, so that exp(-i k . r) is
// periodic on the sheared lattice for every k = sum n_m b_m. Tolerance
// 1e-12 * 2 pi: products of O(L) and O(1/L) numbers, round-off ~1e-15;
// a wrong shear term gives an error ~2 pi delta / L.
template <int D>
void check_reciprocal(double offset_fraction) {
  const Box<D> box{7.3, offset_fraction * 7.3};
  for (int m = 0; m < D; ++m)
    for (int n = 0; n < D; ++n) {
      const double am_bn = dot(box.lattice_vector(m), box.reciprocal_vector(n));
      EXPECT_NEAR(am_bn, m == n ? 2 * M_PI : 0.0, 1e-12 * 2 * M_PI)
          << "a_" << m << " . b_" << n << " with offset " << box.offset;
    }
}

TEST(Observables, ReciprocalVectorsAreDualToShearedLattice2D) { check_reciprocal<2>(0.31); }
TEST(Observables, ReciprocalVectorsAreDualToShearedLattice3D) { check_reciprocal<3>(-0.42); }

}  // namespace
}  // namespace granflow
