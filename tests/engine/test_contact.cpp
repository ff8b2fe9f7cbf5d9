// Physics tests of the contact law (docs/physics.md section 2): two-body force and
// energy against hand-worked numbers, the dashpot, the restitution -> eta map
// and the collision time, Newton's third law, and the elastic force as minus
// the gradient of U (central finite differences) in dense random states;
// the same for the Hertzian law (hand values, gradient in MD and minimiser
// forms, and contact.law's dispatch).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "forces.hpp"
#include "neighbours.hpp"
#include "packing.hpp"
#include "particles.hpp"
#include "tests/support/single_thread.hpp"

namespace granflow {
namespace {

// Machine epsilon; round-off tolerances below are stated as multiples of it
// times the magnitude of the quantity compared.
constexpr double kEps = 2.220446049250313e-16;

template <int D>
Vec<D> make_vec(std::initializer_list<double> v) {
  Vec<D> r;
  int a = 0;
  for (double x : v)
    if (a < D) r[a++] = x;
  return r;
}

// Unit vector not aligned with any axis, so every component of the force is
// exercised: (0.6, 0.8) in 2D, (2, 1, 2)/3 in 3D.
template <int D>
Vec<D> oblique_normal() {
  if constexpr (D == 2)
    return make_vec<2>({0.6, 0.8});
  else
    return make_vec<3>({2.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0});
}

// Two particles: i (radius ri) at c + dist * n, j (radius rj) at c.
template <int D>
Particles<D> pair_state(double ri, double rj, double dist, const Vec<D>& n, const Vec<D>& vi, const Vec<D>& vj,
                        double L) {
  Particles<D> p;
  p.resize(2);
  Vec<D> c;
  for (int a = 0; a < D; ++a) c[a] = 0.5 * L;
  p.position[0] = c + dist * n;
  p.position[1] = c;
  p.velocity[0] = vi;
  p.velocity[1] = vj;
  p.radius = {ri, rj};
  p.species = {std::uint8_t(ri > 0.6), std::uint8_t(rj > 0.6)};
  p.tag = {0, 1};
  return p;
}

template <typename T>
class ContactTest : public ::testing::Test {};
template <int D>
struct Dim {
  static constexpr int value = D;
};
using Dims = ::testing::Types<Dim<2>, Dim<3>>;
TYPED_TEST_SUITE(ContactTest, Dims);

// Radii 0.5 and 0.7 at distance 1.1: overlap 0.1, force k*0.1 along n on i
// (and the opposite on j), energy k*0.01/2, one contact, elastic virial
// r_a f_b. Tolerance 1e-13 relative: the overlap 1.2 - r is a difference of
// O(1) numbers, each carrying a few ulps of round-off from building the
// positions and taking sqrt (~1e-15 absolute), i.e. ~1e-14 relative to the
// overlap 0.1; 1e-13 leaves 10x margin, and any error in the law (a missing
// factor, a wrong sign, r instead of zeta) is O(1) relative.
TYPED_TEST(ContactTest, ElasticPairMatchesHandValues) {
  constexpr int D = TypeParam::value;
  const double k = 1.3;  // not 1, so a missing k_s would show
  const Vec<D> n = oblique_normal<D>();
  Particles<D> p = pair_state<D>(0.5, 0.7, 1.1, n, Vec<D>{}, Vec<D>{}, 10.0);
  Box<D> box{10.0, 0.0};
  PairList<D> list(0.3, 2 * max_radius(p));
  list.build(p, box, 0.0);
  ASSERT_EQ(list.pair_count(), 1u);
  SpringDashpot law{k, 0.4};
  compute_forces(p, box, list, law, 0.0);
  const double tol = 1e-13;
  for (int a = 0; a < D; ++a) {
    EXPECT_NEAR(p.force[0][a], k * 0.1 * n[a], tol) << "component " << a;
    EXPECT_NEAR(p.force[1][a], -k * 0.1 * n[a], tol) << "component " << a;
  }
  const ContactSums<D> s = contact_sums(p, box, list, law, 0.0);
  // Energy error = k zeta * (error of zeta ~1e-15) ~ 1e-16; tolerance 1e-14.
  EXPECT_NEAR(s.energy, 0.5 * k * 0.01, 1e-14);
  EXPECT_EQ(s.contacts, 1);
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) {
      EXPECT_NEAR(s.virial_elastic[a * D + b], 1.1 * n[a] * k * 0.1 * n[b], tol);
      EXPECT_EQ(s.virial_damping[a * D + b], 0.0);  // zero velocities: the dashpot term is exactly 0
    }
}

// With a relative velocity v_ij = vn n + (tangential part), the force is
// (k zeta - eta vn) n: the dashpot -eta vn along n, and no tangential force
// (frictionless). Hand values: zeta = 0.1, vn = -0.3 (approaching),
// eta = 0.4, k = 1.3 -> |f| = 0.13 + 0.12 = 0.25. The damping virial is
// r_a (-eta vn n_b). The energy does not depend on the velocity.
// Tolerance 1e-13 absolute, as above (round-off of O(1) quantities).
TYPED_TEST(ContactTest, DashpotUsesNormalRelativeVelocityOnly) {
  constexpr int D = TypeParam::value;
  const double k = 1.3, eta = 0.4, vn = -0.3;
  const Vec<D> n = oblique_normal<D>();
  // A tangential vector t perpendicular to n.
  Vec<D> t;
  if constexpr (D == 2)
    t = make_vec<2>({-0.8, 0.6});
  else
    t = make_vec<3>({1.0 / 3.0, 2.0 / 3.0, -2.0 / 3.0});
  ASSERT_NEAR(dot(n, t), 0.0, 1e-15);
  // Split the relative velocity between the two particles, with a common drift.
  Vec<D> drift;
  drift[0] = 0.37;
  const Vec<D> vi = drift + 0.25 * (vn * n + 0.9 * t);
  const Vec<D> vj = drift - 0.75 * (vn * n + 0.9 * t);
  Particles<D> p = pair_state<D>(0.5, 0.7, 1.1, n, vi, vj, 10.0);
  Box<D> box{10.0, 0.0};
  PairList<D> list(0.3, 2 * max_radius(p));
  list.build(p, box, 0.0);
  SpringDashpot law{k, eta};
  compute_forces(p, box, list, law, 0.0);
  const double fmag = k * 0.1 - eta * vn;  // 0.25
  ASSERT_NEAR(fmag, 0.25, 1e-15);
  for (int a = 0; a < D; ++a) {
    EXPECT_NEAR(p.force[0][a], fmag * n[a], 1e-13) << "component " << a;
    EXPECT_NEAR(p.force[1][a], -fmag * n[a], 1e-13) << "component " << a;
  }
  const ContactSums<D> s = contact_sums(p, box, list, law, 0.0);
  EXPECT_NEAR(s.energy, 0.5 * k * 0.01, 1e-14);
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) {
      EXPECT_NEAR(s.virial_elastic[a * D + b], 1.1 * n[a] * (k * 0.1) * n[b], 1e-13);
      EXPECT_NEAR(s.virial_damping[a * D + b], 1.1 * n[a] * (-eta * vn) * n[b], 1e-13);
    }
}

// A pair that is in the list (within the skin) but separated by 1e-9 gets
// exactly zero force and energy, even when approaching fast (the dashpot
// acts only in contact). Exact comparison: the law's "zero otherwise" is an
// exact zero, not a small number.
TYPED_TEST(ContactTest, SeparatedPairFeelsExactlyZero) {
  constexpr int D = TypeParam::value;
  const Vec<D> n = oblique_normal<D>();
  Particles<D> p = pair_state<D>(0.5, 0.7, 1.2 + 1e-9, n, -2.0 * n, 2.0 * n, 10.0);
  Box<D> box{10.0, 0.0};
  PairList<D> list(0.3, 2 * max_radius(p));
  list.build(p, box, 0.0);
  ASSERT_EQ(list.pair_count(), 1u);  // the law, not the list, must give the zero
  SpringDashpot law{1.0, 0.5};
  compute_forces(p, box, list, law, 0.0);
  for (int a = 0; a < D; ++a) {
    EXPECT_EQ(p.force[0][a], 0.0);
    EXPECT_EQ(p.force[1][a], 0.0);
  }
  const ContactSums<D> s = contact_sums(p, box, list, law, 0.0);
  EXPECT_EQ(s.energy, 0.0);
  EXPECT_EQ(s.contacts, 0);
  for (int c = 0; c < D * D; ++c) {
    EXPECT_EQ(s.virial_elastic[c], 0.0);
    EXPECT_EQ(s.virial_damping[c], 0.0);
  }
}

// A separating pair still in contact: zeta = 0.01, vn = +0.5, eta = 0.5,
// k = 1 -> k zeta - eta vn = 0.01 - 0.25 = -0.24: attractive, and the model
// says it must NOT be clipped to zero (docs/physics.md section 2). Tolerance
// 1e-13 absolute (round-off of O(1) quantities; clipping would give an O(0.2)
// error).
TYPED_TEST(ContactTest, SeparatingPairIsSlightlyAttractiveNotClipped) {
  constexpr int D = TypeParam::value;
  const Vec<D> n = oblique_normal<D>();
  Particles<D> p = pair_state<D>(0.5, 0.7, 1.19, n, 0.25 * n, -0.25 * n, 10.0);
  Box<D> box{10.0, 0.0};
  PairList<D> list(0.3, 2 * max_radius(p));
  list.build(p, box, 0.0);
  SpringDashpot law{1.0, 0.5};
  compute_forces(p, box, list, law, 0.0);
  const double fmag = 1.0 * 0.01 - 0.5 * 0.5;
  EXPECT_LT(dot(p.force[0], n), 0.0) << "the total normal force must be attractive";
  for (int a = 0; a < D; ++a) {
    EXPECT_NEAR(p.force[0][a], fmag * n[a], 1e-13);
    EXPECT_NEAR(p.force[1][a], -fmag * n[a], 1e-13);
  }
  const ContactSums<D> s = contact_sums(p, box, list, law, 0.0);
  EXPECT_EQ(s.contacts, 1);
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) EXPECT_NEAR(s.virial_damping[a * D + b], 1.19 * n[a] * (-0.25) * n[b], 1e-13);
}

// eta and t_c for the seed's e = 0.7 (m = k = 1), against values worked out
// independently (30-digit arithmetic of the formulas of docs/physics.md section 2):
// eta = 0.159535240921159, t_c = pi / sqrt(2 - eta^2) = 2.235712572841493.
// (docs/physics.md prints t_c = 2.2359...; its own formula gives 2.23571..., which
// is also the only value consistent with e = exp(-eta t_c / m) = 0.7.)
// Tolerance 1e-13 relative: a handful of libm operations (log, sqrt),
// each correct to ~1 ulp.
TEST(Contact, RestitutionSetsDampingAndCollisionTime) {
  const SpringDashpot law = SpringDashpot::from_restitution(1.0, 0.7);
  EXPECT_EQ(law.stiffness, 1.0);
  EXPECT_NEAR(law.damping, 0.1595352409211592, 1e-13 * 0.16);
  EXPECT_NEAR(law.collision_time(), 2.235712572841493, 1e-13 * 2.24);
  EXPECT_NEAR(law.time_unit(), 0.1595352409211592, 1e-13 * 0.16);
  // Damped oscillator of reduced mass m/2: the amplitude decays as
  // exp(-(eta/m) t), so after one collision e = exp(-eta t_c / m).
  EXPECT_NEAR(std::exp(-law.damping * law.collision_time()), 0.7, 1e-13);
  // e = 1: no damping, t_c = pi / sqrt(2 k / m).
  const SpringDashpot elastic = SpringDashpot::from_restitution(1.0, 1.0);
  EXPECT_EQ(elastic.damping, 0.0);
  EXPECT_NEAR(elastic.collision_time(), M_PI / std::sqrt(2.0), 1e-14);
}

// Round trip e -> eta -> e = exp(-pi / sqrt(2 m k / eta^2 - 1)) for several
// e, k and m (a non-unit mass checks where m enters). Tolerance 1e-12
// relative: the inversion goes through log/sqrt/exp of O(1..100) numbers,
// each ~1 ulp; the error of a wrong formula is O(1).
TEST(Contact, RestitutionRoundTripWithMassAndStiffness) {
  for (double e : {0.05, 0.3, 0.7, 0.95, 0.999})
    for (double k : {1.0, 2.5})
      for (double m : {1.0, 3.0}) {
        const SpringDashpot law = SpringDashpot::from_restitution(k, e, m);
        const double eta = law.damping;
        const double e_back = std::exp(-M_PI / std::sqrt(2.0 * m * k / (eta * eta) - 1.0));
        EXPECT_NEAR(e_back, e, 1e-12 * e) << "e=" << e << " k=" << k << " m=" << m;
        // Same via the collision time: e = exp(-(eta/m) t_c(m)).
        EXPECT_NEAR(std::exp(-eta / m * law.collision_time(m)), e, 1e-12 * e);
        EXPECT_NEAR(law.collision_time(m), M_PI / std::sqrt(2.0 * k / m - eta * eta / (m * m)), 1e-13 * 10);
      }
}

// Dense random state: N particles of the 50:50 mixture at volume fraction
// phi, in a Lees-Edwards box with a nonzero offset, wrapped into the cell.
template <int D>
Particles<D> dense_state(int n, double phi, double offset_fraction, std::uint64_t seed, Box<D>& box) {
  box.L = box_length_for<D>(n, 1.4, phi);
  box.offset = offset_fraction * box.L;
  Particles<D> p = random_mixture<D>(n, 1.4, box, seed);
  for (auto& r : p.position) r = box.wrap(r);
  return p;
}

// The elastic force of `law` is minus the gradient of its U (as reported by
// contact_sums, or energy_and_forces for a minimiser's law; for the linear
// law U = sum k zeta^2 / 2): each coordinate of each particle is moved by
// +-h and -(U(+h) - U(-h)) / (2h) compared with the force from
// compute_forces (velocities zero, so the dashpot does not contribute).
// Tolerance: the central difference has truncation error h^2 |U'''| / 6 with
// |U'''| ~ k / r ~ 1, i.e. ~2e-13 at h = 1e-6, and round-off
// ~ eps |U| / h ~ 2e-10 |U| (|U| ~ 1 here); 1e-7 * max(1, |U|) leaves ample
// margin, while a wrong sign, factor or direction gives errors ~|F| ~ 0.1.
// (A contact exactly at zeta = 0 within +-h would add O(k h) = 1e-6: U' is
// continuous there, only U'' jumps; random states avoid it with probability
// ~1 - 1e-5.) The pair list built once stays valid for +-1e-6 moves. The
// largest |F| must exceed min_force, so the state tests something.
template <int D, class Law>
void check_gradient(const Law& law, int n, double phi, std::uint64_t seed, double min_force) {
  Box<D> box;
  Particles<D> p = dense_state<D>(n, phi, 0.31, seed, box);
  PairList<D> list(0.3, 2 * max_radius(p));
  list.build(p, box, 0.0);
  const auto energy = [&] {
    if constexpr (Law::uses_velocity)
      return contact_sums(p, box, list, law, 0.0).energy;
    else
      return energy_and_forces(p, box, list, law).energy;
  };
  compute_forces(p, box, list, law, 0.0);
  const std::vector<Vec<D>> force = p.force;
  const double u0 = energy();
  ASSERT_GT(u0, 0.0);
  const double h = 1e-6, tol = 1e-7 * std::max(1.0, u0);
  double fmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < D; ++a) {
      const double x0 = p.position[i][a];
      p.position[i][a] = x0 + h;
      const double up = energy();
      p.position[i][a] = x0 - h;
      const double um = energy();
      p.position[i][a] = x0;
      const double fd = -(up - um) / (2 * h);
      EXPECT_NEAR(force[i][a], fd, tol) << "particle " << i << " component " << a;
      fmax = std::max(fmax, std::abs(fd));
    }
  EXPECT_GT(fmax, min_force) << "the state should be dense enough for the test to mean something";
}

TEST(Contact, ElasticForceIsMinusGradientOfEnergy2D) { check_gradient<2>(SpringDashpot{1.0, 0.7}, 24, 0.9, 11, 0.05); }
TEST(Contact, ElasticForceIsMinusGradientOfEnergy3D) { check_gradient<3>(SpringDashpot{1.0, 0.7}, 32, 0.7, 12, 0.05); }

// Newton's third law per pair, including a pair that meets through the
// Lees-Edwards image, with velocities and shear rate: computing the pair
// with its members in one order and then in the other order gives
// f_ij = -f_ji (each ordering stores the pair once, from the other side, so
// this checks that the image, the normal and the shear-flow part of the
// relative velocity are antisymmetric). Tolerance 1e-14 absolute: the two
// orderings do the same arithmetic up to signs, so they agree to ~ulp of
// the O(1) force.
TYPED_TEST(ContactTest, PairForceIsAntisymmetricAcrossShearBoundary) {
  constexpr int D = TypeParam::value;
  const double L = 8.0, offset = 2.9, gd = 0.3;
  Box<D> box{L, offset};
  // A near the bottom (y = 0.2), B near the top; B meets A's upper image A + a2.
  Vec<D> ra, rb, va, vb;
  ra[0] = 1.0;
  ra[1] = 0.2;
  rb[0] = 1.0 + offset + 0.5;
  rb[1] = L - 0.55;
  va[0] = 0.1;
  va[1] = -0.2;
  vb[0] = -0.3;
  vb[1] = 0.15;
  if constexpr (D == 3) {
    ra[2] = 4.0;
    rb[2] = 4.3;
    va[2] = 0.05;
    vb[2] = -0.12;
  }
  const SpringDashpot law{1.0, 0.6};
  Vec<D> f_on_a[2], f_on_b[2];
  for (int order = 0; order < 2; ++order) {
    Particles<D> p;
    p.resize(2);
    const int ia = order, ib = 1 - order;
    p.position[ia] = ra;
    p.position[ib] = rb;
    p.velocity[ia] = va;
    p.velocity[ib] = vb;
    p.radius[ia] = 0.5;
    p.radius[ib] = 0.7;
    p.species[ia] = 0;
    p.species[ib] = 1;
    p.tag[ia] = 0;
    p.tag[ib] = 1;
    PairList<D> list(0.3, 1.4);
    list.build(p, box, 0.0);
    ASSERT_EQ(list.pair_count(), 1u);
    compute_forces(p, box, list, law, gd);
    f_on_a[order] = p.force[ia];
    f_on_b[order] = p.force[ib];
  }
  ASSERT_GT(norm2(f_on_a[0]), 1e-4) << "the pair must be in contact";
  for (int a = 0; a < D; ++a) {
    EXPECT_NEAR(f_on_a[0][a], -f_on_b[0][a], 1e-14);
    EXPECT_NEAR(f_on_a[0][a], f_on_a[1][a], 1e-14) << "depends on which member stores the pair";
    EXPECT_NEAR(f_on_b[0][a], f_on_b[1][a], 1e-14);
  }
}

// In a dense random sheared state with velocities, the forces sum to zero:
// every pair force enters once with each sign. Tolerance: the sum of N
// vectors of size ~|f| has round-off ~ eps * sum_i |f_i| (times a small
// factor for the pass-2 partial sums); 1e2 * eps * sum_i |f_i| is a margin of
// ~100, and a single missing reaction would give an O(|f|) error.
template <int D>
void check_force_sum(int n, double phi) {
  Box<D> box;
  Particles<D> p = dense_state<D>(n, phi, 0.45, 7, box);
  std::mt19937_64 g(3);
  for (auto& v : p.velocity)
    for (int a = 0; a < D; ++a) v[a] = unit_uniform(g) - 0.5;
  PairList<D> list(0.3, 2 * max_radius(p));
  list.rebuild(p, box, 0.0);
  compute_forces(p, box, list, SpringDashpot{1.0, 0.5}, 0.2);
  Vec<D> sum;
  double scale = 0;
  for (const auto& f : p.force) {
    sum += f;
    scale += std::sqrt(norm2(f));
  }
  ASSERT_GT(scale, 1.0);
  for (int a = 0; a < D; ++a) EXPECT_NEAR(sum[a], 0.0, 1e2 * kEps * scale);
}

TEST(Contact, ForcesSumToZeroInShearedState2D) { check_force_sum<2>(64, 0.9); }
TEST(Contact, ForcesSumToZeroInShearedState3D) { check_force_sum<3>(64, 0.7); }

// ---------------------------------------------------------------------------
// The Hertzian law (HertzSpringDashpot, Hertz): the linear spring and
// dashpot times sqrt(zeta R_eff), R_eff = R_i R_j / (R_i + R_j).

// Radii 0.5 and 0.7 at distance 1.1 approaching at vn = -0.3: zeta = 0.1,
// R_eff = 0.35/1.2, s = sqrt(zeta R_eff); |f| = s (k zeta - eta vn) along n,
// spring part s k zeta, dashpot part -s eta vn, U = (2/5) k sqrt(R_eff)
// zeta^(5/2). Tolerances as in the linear hand-value tests (1e-13: round-off
// of O(1) numbers; a missing factor is O(1) relative).
TYPED_TEST(ContactTest, HertzPairMatchesHandValues) {
  constexpr int D = TypeParam::value;
  const double k = 1.3, eta = 0.4, vn = -0.3;
  const Vec<D> n = oblique_normal<D>();
  Particles<D> p = pair_state<D>(0.5, 0.7, 1.1, n, 0.5 * vn * n, -0.5 * vn * n, 10.0);
  Box<D> box{10.0, 0.0};
  PairList<D> list(0.3, 2 * max_radius(p));
  list.build(p, box, 0.0);
  ASSERT_EQ(list.pair_count(), 1u);
  const HertzSpringDashpot law{k, eta};
  compute_forces(p, box, list, law, 0.0);
  const double reff = 0.5 * 0.7 / 1.2, s = std::sqrt(0.1 * reff);
  const double fel = s * k * 0.1, fdm = -s * eta * vn;
  const double tol = 1e-13;
  for (int a = 0; a < D; ++a) {
    EXPECT_NEAR(p.force[0][a], (fel + fdm) * n[a], tol) << "component " << a;
    EXPECT_NEAR(p.force[1][a], -(fel + fdm) * n[a], tol) << "component " << a;
  }
  const ContactSums<D> sums = contact_sums(p, box, list, law, 0.0);
  EXPECT_NEAR(sums.energy, 0.4 * k * std::sqrt(reff) * std::pow(0.1, 2.5), 1e-14);
  EXPECT_NEAR(sums.elastic_force, fel, tol);
  EXPECT_EQ(sums.contacts, 1);
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) {
      EXPECT_NEAR(sums.virial_elastic[a * D + b], 1.1 * n[a] * fel * n[b], tol);
      EXPECT_NEAR(sums.virial_damping[a * D + b], 1.1 * n[a] * fdm * n[b], tol);
    }
  // The velocity-free form: the spring part alone, the same energy.
  const ContactSums<D> still = energy_and_forces(p, box, list, Hertz{k});
  for (int a = 0; a < D; ++a) EXPECT_NEAR(p.force[0][a], fel * n[a], tol) << "component " << a;
  EXPECT_EQ(still.energy, sums.energy);
  // Apart (zeta < 0) exactly nothing, and no NaN from the root.
  Particles<D> q = pair_state<D>(0.5, 0.7, 1.25, n, 0.5 * vn * n, -0.5 * vn * n, 10.0);
  PairList<D> qlist(0.3, 2 * max_radius(q));
  qlist.build(q, box, 0.0);
  ASSERT_EQ(qlist.pair_count(), 1u);
  compute_forces(q, box, qlist, law, 0.0);
  for (int a = 0; a < D; ++a) EXPECT_EQ(q.force[0][a], 0.0);
  const ContactSums<D> apart = contact_sums(q, box, qlist, law, 0.0);
  EXPECT_EQ(apart.energy, 0.0);
  EXPECT_EQ(apart.contacts, 0);
}

// The Hertz elastic force is minus the gradient of U = sum (2/5) k
// sqrt(R_eff) zeta^(5/2), by central differences as check_gradient, for the
// MD law (HertzSpringDashpot at zero velocities) and the minimisers' law
// (Hertz through energy_and_forces). Tolerance as there: truncation
// h^2 |U'''| / 6 with |U'''| = (3/4) k sqrt(R_eff / zeta), large only for a
// tiny overlap (~1e-10 even at zeta = 1e-6, h = 1e-6), round-off
// ~ eps |U| / h; 1e-7 max(1, |U|), while a wrong exponent or factor gives
// errors ~|F| > 0.02.
TEST(Contact, HertzForceIsMinusGradientOfEnergy2D) {
  check_gradient<2>(HertzSpringDashpot{1.3, 0.7}, 24, 0.9, 11, 0.02);
}
TEST(Contact, HertzForceIsMinusGradientOfEnergy3D) {
  check_gradient<3>(HertzSpringDashpot{1.3, 0.7}, 32, 0.7, 12, 0.02);
}
TEST(Contact, HertzMinimiserForceIsMinusGradientOfEnergy2D) { check_gradient<2>(Hertz{0.8}, 24, 0.9, 13, 0.02); }
TEST(Contact, HertzMinimiserForceIsMinusGradientOfEnergy3D) { check_gradient<3>(Hertz{0.8}, 32, 0.7, 14, 0.02); }

// contact.law's choice: with_law hands the callee the linear law's k and eta
// in the chosen form.
TEST(Contact, WithLawPicksTheConfiguredForm) {
  const SpringDashpot lin{1.3, 0.4};
  int calls = 0;
  with_law(ContactLawKind::hertz, lin, [&](const auto& law) {
    using L = std::remove_cvref_t<decltype(law)>;
    EXPECT_TRUE((std::is_same_v<L, HertzSpringDashpot>));
    if constexpr (std::is_same_v<L, HertzSpringDashpot>) {
      EXPECT_EQ(law.stiffness, 1.3);
      EXPECT_EQ(law.damping, 0.4);
    }
    ++calls;
  });
  with_law(ContactLawKind::linear, lin, [&](const auto& law) {
    EXPECT_TRUE((std::is_same_v<std::remove_cvref_t<decltype(law)>, SpringDashpot>));
    ++calls;
  });
  with_law(ContactLawKind::hertz, Harmonic{0.9}, [&](const auto& law) {
    using L = std::remove_cvref_t<decltype(law)>;
    EXPECT_TRUE((std::is_same_v<L, Hertz>));
    EXPECT_EQ(law.stiffness, 0.9);
    EXPECT_TRUE((std::is_same_v<decltype(energy_only(law)),
                                std::conditional_t<std::is_same_v<L, Hertz>, HertzEnergyOnly, HarmonicEnergyOnly>>));
    ++calls;
  });
  EXPECT_EQ(calls, 3);
}

}  // namespace
}  // namespace granflow
