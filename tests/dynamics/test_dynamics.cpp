// Physics tests of the MD driver (dynamics/md_system.hpp, docs/physics.md
// sections 2-3): restitution of a binary collision and its convergence in
// dt, energy conservation of the elastic system at second order in dt,
// momentum conservation (and the exact SLLOD momentum balance under shear),
// the dashpot of a pair across the Lees-Edwards boundary against a hand
// computation, and SLLOD vs affine-remap differing at O(gammadot); for the
// Hertzian law the undamped collision time and peak overlap against the
// analytic Hertz values, and energy conservation at second order.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "dynamics/md_system.hpp"
#include "forces.hpp"
#include "neighbours.hpp"
#include "packing.hpp"
#include "particles.hpp"
#include "tests/support/single_thread.hpp"

namespace granflow {
namespace {

constexpr double kEps = 2.220446049250313e-16;

template <int D>
Vec<D> oblique_normal() {
  Vec<D> n;
  if constexpr (D == 2) {
    n[0] = 0.6;
    n[1] = 0.8;
  } else {
    n[0] = 2.0 / 3.0;
    n[1] = 1.0 / 3.0;
    n[2] = 2.0 / 3.0;
  }
  return n;
}

// Velocities in tag order.
template <int D>
std::vector<Vec<D>> velocities_by_tag(const Particles<D>& p) {
  std::vector<Vec<D>> v(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) v[p.tag[i]] = p.velocity[i];
  return v;
}

template <int D>
Vec<D> total_momentum(const Particles<D>& p) {
  Vec<D> s;
  for (const auto& v : p.velocity) s += p.mass * v;
  return s;
}

template <int D>
double momentum_scale(const Particles<D>& p) {
  double s = 0;
  for (const auto& v : p.velocity) s += p.mass * std::sqrt(norm2(v));
  return s;
}

// Random 50:50 mixture at volume fraction phi with uniform random velocities
// in [-vs/2, vs/2]^d (plus a drift), box offset `offset_fraction` L.
template <int D>
Particles<D> random_state(int n, double phi, double vs, std::uint64_t seed, Box<D>& box, double offset_fraction = 0.0,
                          Vec<D> drift = {}) {
  box.L = box_length_for<D>(n, 1.4, phi);
  box.offset = offset_fraction * box.L;
  Particles<D> p = random_mixture<D>(n, 1.4, box, seed);
  std::mt19937_64 g(seed + 1000);
  for (auto& v : p.velocity) {
    for (int a = 0; a < D; ++a) v[a] = vs * (unit_uniform(g) - 0.5);
    v += drift;
  }
  return p;
}

// ---------------------------------------------------------------------------
// (a) Binary collision: restitution.

// Head-on collision of R = 0.5 and R = 0.7 (equal masses), approaching at
// relative speed 1 along an oblique n, starting at surface gap `gap`, in a
// box of side 20 (no other images in reach). Returns the measured
// restitution -(v_rel,after . n) / (v_rel,before . n), read after the pair
// has separated (free flight: the velocities are then constant).
// Radii 0.5 and 0.7 at the centre of a box of side 20, `gap` apart along
// oblique_normal, approaching each other at relative speed `speed`.
template <int D>
Particles<D> head_on_pair(double gap, double speed) {
  const Vec<D> n = oblique_normal<D>();
  Particles<D> p;
  p.resize(2);
  Vec<D> c;
  for (int a = 0; a < D; ++a) c[a] = 10.0;
  const double half = 0.5 * (1.2 + gap);
  p.position[0] = c - half * n;
  p.position[1] = c + half * n;
  p.radius = {0.5, 0.7};
  p.species = {0, 1};
  p.tag = {0, 1};
  p.velocity[0] = 0.5 * speed * n;
  p.velocity[1] = -0.5 * speed * n;
  return p;
}

template <int D>
double measured_restitution(double dt_over_tc, double gap) {
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.7);
  const double tc = par.law.collision_time();
  par.dt = dt_over_tc * tc;
  par.gammadot = 0;
  const Vec<D> n = oblique_normal<D>();
  dynamics::MdSystem<D> s(head_on_pair<D>(gap, 1.0), Box<D>{20.0, 0.0}, par);
  s.start();
  const std::int64_t steps = std::int64_t(std::ceil((gap + tc + 1.0) / par.dt));
  for (std::int64_t k = 0; k < steps; ++k) s.advance(false);
  const auto& q = s.particles();
  const auto idx = q.index_of_tag();
  const Vec<D> dr = q.position[idx[1]] - q.position[idx[0]];
  EXPECT_GT(std::sqrt(norm2(dr)), 1.2 + 0.5) << "the pair should have separated";
  const Vec<D> vrel = q.velocity[idx[1]] - q.velocity[idx[0]];
  return dot(vrel, n) / 1.0;  // before: v_rel . n = -1
}

// Restitution averaged over the phase of the contact onset within a time
// step (M = 16 gaps spread evenly over one step of relative travel v dt).
// Why average: the dashpot makes the force jump at contact onset (0 ->
// eta |vn|) and at separation (-eta vn -> 0); the step in which the jump
// falls carries an impulse error of up to eta |vn| dt, so one collision's e
// has an O(dt) error whose coefficient depends on that phase (measured
// e = 0.6971..0.7075 over phases at t_c/50; LAMMPS gran/hooke gives 0.6971
// there). The phase average is the smooth O(dt) error of the scheme.
template <int D>
void check_restitution() {
  const SpringDashpot law = SpringDashpot::from_restitution(1.0, 0.7);
  const double tc = law.collision_time(), eta = law.damping, e = 0.7;
  const int M = 16;
  double err[3];
  const int divisions[3] = {50, 100, 200};
  for (int k = 0; k < 3; ++k) {
    const double dt = tc / divisions[k];
    double sum = 0;
    for (int m = 0; m < M; ++m) {
      const double ek = measured_restitution<D>(1.0 / divisions[k], 0.2 + dt * (m + 0.5) / M);
      // Each single collision: |e - 0.7| <= 2 eta (1 + e) dt / m, the
      // impulse of the two force jumps (eta v_in at onset, eta v_out at
      // separation) over at most one step each, acting on the relative
      // velocity with 1/m + 1/m, divided by v_in = 1.
      EXPECT_NEAR(ek, e, 2.0 * eta * (1.0 + e) * dt) << "t_c/" << divisions[k] << " phase " << m;
      sum += ek;
    }
    err[k] = std::abs(sum / M - e);
    ::testing::Test::RecordProperty("restitution_error_tc_over_" + std::to_string(divisions[k]),
                                    std::to_string(err[k]));
  }
  // Accuracy target at dt = t_c/200: within 1e-3 (measured 2.0e-4).
  EXPECT_LT(err[2], 1e-3);
  // Convergence: with the dashpot evaluated at half-step velocities and the
  // force jumps at onset and separation the scheme is first order in dt for
  // e, so halving dt should halve the error (measured 8.3e-4, 4.0e-4,
  // 2.0e-4): require a ratio in [1.5, 4.5], i.e. clearly converging, at
  // most second order.
  EXPECT_GT(err[0], err[1]);
  EXPECT_GT(err[1], err[2]);
  EXPECT_GT(err[0] / err[1], 1.5);
  EXPECT_GT(err[1] / err[2], 1.5);
  EXPECT_LT(err[0] / err[1], 4.5);
  EXPECT_LT(err[1] / err[2], 4.5);
}

TEST(Dynamics, BinaryCollisionRestitution2D) { check_restitution<2>(); }
TEST(Dynamics, BinaryCollisionRestitution3D) { check_restitution<3>(); }

// ---------------------------------------------------------------------------
// (b) Energy conservation with eta = 0.

// A dense state without the huge overlaps of random placement: random
// positions relaxed by strongly damped MD (e = 0.2, `relax` steps), then
// given random peculiar velocities of size vs.
template <int D>
Particles<D> relaxed_state(int n, double phi, double vs, std::uint64_t seed, Box<D>& box, int relax = 1500) {
  Particles<D> p = random_state<D>(n, phi, 0.0, seed, box);
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.2);
  par.dt = par.law.collision_time() / 50;
  dynamics::MdSystem<D> s(p, box, par);
  s.start();
  for (int k = 0; k < relax; ++k) s.advance(false);
  p = s.particles();
  box = s.box();
  std::mt19937_64 g(seed + 7);
  for (auto& v : p.velocity)
    for (int a = 0; a < D; ++a) v[a] = vs * (unit_uniform(g) - 0.5);
  return p;
}

// Max over the run of |E(t) - E(0)| / E(0), E = K + U, for an elastic
// (e = 1) dense state with random velocities, no shear, over 10 t_c. The
// state is pre-relaxed (500 damped steps): raw random placement can put two
// particles almost on top of each other, where the curvature of
// k (R - r)^2 / 2, ~k R / r, diverges and no dt is small enough (measured:
// error ratios between 0.6 and 20 for halving dt over 20 such states).
template <int D>
double energy_error(int n, double phi, int divisions, std::uint64_t seed,
                    ContactLawKind kind = ContactLawKind::linear) {
  Box<D> box;
  Particles<D> p = relaxed_state<D>(n, phi, 1.0, seed, box, 500);
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 1.0);
  par.contact_law = kind;
  EXPECT_EQ(par.law.damping, 0.0);
  par.dt = par.law.collision_time() / divisions;
  dynamics::MdSystem<D> s(p, box, par);
  s.start();
  const auto o0 = s.observe();
  const double e0 = o0.kinetic_energy + o0.potential_energy;
  EXPECT_GT(o0.coordination, double(D)) << "the state should be dense (many contacts)";
  double worst = 0;
  for (int k = 0; k < 10 * divisions; ++k) {
    s.advance(false);
    const auto o = s.observe();
    worst = std::max(worst, std::abs(o.kinetic_energy + o.potential_energy - e0) / e0);
  }
  return worst;
}

// Bound: |dE|/E <= C (dt/t_c)^2 with C = 5. Velocity Verlet conserves a
// shadow energy; for one harmonic contact (reduced mass m/2, omega t_c = pi)
// the energy itself oscillates with relative amplitude (omega dt)^2/4 =
// (pi^2/4) (dt/t_c)^2 ~ 2.5 (dt/t_c)^2 when all energy is in the spring; in a
// dense packing stiffer collective modes and contact switching change the
// prefactor by O(1) (measured C <= 3.0 over 20 relaxed states per dimension
// at t_c/50..t_c/200), so C = 5 is the harmonic estimate times 2. Second order:
// halving dt must divide the error by ~4; accepted range [2.5, 6.5] (4 within
// a factor 1.6) because the error is a maximum over a chaotic trajectory
// that differs (slightly) between the two step sizes (measured ratios
// 3.1..5.8 over 20 seeds x 2 dimensions x 2 halvings; first order would
// give 2, third order 8).
template <int D>
void check_energy(int n, double phi, std::uint64_t seed, ContactLawKind law = ContactLawKind::linear) {
  const double e50 = energy_error<D>(n, phi, 50, seed, law);
  const double e100 = energy_error<D>(n, phi, 100, seed, law);
  const double e200 = energy_error<D>(n, phi, 200, seed, law);
  const std::string prefix = law == ContactLawKind::hertz ? "hertz_" : "";
  ::testing::Test::RecordProperty(prefix + "energy_error_tc50", std::to_string(e50));
  ::testing::Test::RecordProperty(prefix + "energy_error_tc100", std::to_string(e100));
  ::testing::Test::RecordProperty(prefix + "energy_error_tc200", std::to_string(e200));
  const double C = 5.0;
  EXPECT_LT(e50, C / (50.0 * 50.0));
  EXPECT_LT(e100, C / (100.0 * 100.0));
  EXPECT_LT(e200, C / (200.0 * 200.0));
  EXPECT_GT(e50 / e100, 2.5);
  EXPECT_LT(e50 / e100, 6.5);
  EXPECT_GT(e100 / e200, 2.5);
  EXPECT_LT(e100 / e200, 6.5);
}

TEST(Dynamics, ElasticEnergyConservedAtSecondOrder2D) { check_energy<2>(64, 0.86, 5); }
TEST(Dynamics, ElasticEnergyConservedAtSecondOrder3D) { check_energy<3>(64, 0.66, 5); }

// ---------------------------------------------------------------------------
// (c) Momentum.

// Without shear the total momentum sum m du is conserved (pair forces are
// equal and opposite, the dashpot included). Tolerance 1e-12 relative to
// sum |p_i|: each step adds N force kicks whose sum is zero up to
// ~eps sum |f| dt, and re-summing the momentum costs ~eps N |p|; over 300
// steps the accumulated round-off is ~1e-14 (random walk; worst case
// ~300 * 64 * eps ~ 4e-12 is never approached), while a missing reaction
// force would give O(|f| dt) = O(1e-3) per step.
template <int D>
void check_momentum_no_shear(ShearScheme scheme) {
  Box<D> box;
  Vec<D> drift;
  drift[0] = 0.3;
  drift[1] = -0.2;
  if constexpr (D == 3) drift[2] = 0.1;
  Particles<D> p = random_state<D>(64, D == 2 ? 0.85 : 0.64, 0.6, 21, box, 0.0, drift);
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.7);
  par.dt = par.law.collision_time() / 50;
  par.scheme = scheme;
  dynamics::MdSystem<D> s(p, box, par);
  s.start();
  const Vec<D> p0 = total_momentum(s.particles());
  for (int k = 0; k < 300; ++k) {
    s.advance(false);
    const Vec<D> pk = total_momentum(s.particles());
    const double tol = 1e-12 * momentum_scale(s.particles());
    for (int a = 0; a < D; ++a) ASSERT_NEAR(pk[a], p0[a], tol) << "step " << k << " component " << a;
  }
  EXPECT_GT(s.pair_list().builds(), 1) << "the run should cross pair-list rebuilds (particle reordering)";
}

TEST(Dynamics, MomentumConservedWithoutShear2D) { check_momentum_no_shear<2>(ShearScheme::sllod); }
TEST(Dynamics, MomentumConservedWithoutShear3D) { check_momentum_no_shear<3>(ShearScheme::sllod); }

// Under shear in SLLOD form, m d(du)/dt = F - m gammadot du_y e_x. Summed over
// particles (sum F = 0): P_y and P_z are conserved and P_x(t) = P_x(0) -
// gammadot P_y t exactly; the velocity-Verlet splitting applies the term as
// -gammadot (dt/2) P_y twice per step with P_y constant, so after n steps
// P_x = P_x(0) - gammadot P_y(0) n dt up to round-off (same 1e-12 relative
// tolerance as above; a missing or doubled SLLOD term would give an error
// gammadot P_y n dt ~ 1e-1 here). With affine-remap the velocity equation has
// no such term: P is conserved. The forces, across the moving Lees-Edwards
// boundary, sum to zero at every step (tolerance 1e2 eps sum |f_i|, the
// round-off of summing N vectors of size |f|).
template <int D>
void check_momentum_under_shear(ShearScheme scheme) {
  Box<D> box;
  Vec<D> drift;
  drift[0] = 0.1;
  drift[1] = 0.25;
  if constexpr (D == 3) drift[2] = -0.15;
  Particles<D> p = random_state<D>(64, D == 2 ? 0.85 : 0.64, 0.6, 22, box, 0.47, drift);
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.7);
  par.dt = par.law.collision_time() / 50;
  par.gammadot = 0.05;
  par.scheme = scheme;
  dynamics::MdSystem<D> s(p, box, par);
  s.start();
  const Vec<D> p0 = total_momentum(s.particles());
  ASSERT_GT(std::abs(p0[1]), 1.0);
  for (int k = 1; k <= 300; ++k) {
    s.advance(false);
    const auto& q = s.particles();
    Vec<D> expect = p0;
    if (scheme == ShearScheme::sllod) expect[0] -= par.gammadot * p0[1] * k * par.dt;
    const Vec<D> pk = total_momentum(q);
    const double tol = 1e-12 * momentum_scale(q);
    for (int a = 0; a < D; ++a) ASSERT_NEAR(pk[a], expect[a], tol) << "step " << k << " component " << a;
    Vec<D> fsum;
    double fscale = 0;
    for (const auto& f : q.force) {
      fsum += f;
      fscale += std::sqrt(norm2(f));
    }
    for (int a = 0; a < D; ++a) ASSERT_NEAR(fsum[a], 0.0, 1e2 * kEps * fscale) << "step " << k;
  }
  // The run crosses the shear boundary often enough to matter: strain 0.67.
  EXPECT_NEAR(s.strain(), 300 * par.dt * par.gammadot, 1e-12);
}

TEST(Dynamics, SllodMomentumBalanceUnderShear2D) { check_momentum_under_shear<2>(ShearScheme::sllod); }
TEST(Dynamics, SllodMomentumBalanceUnderShear3D) { check_momentum_under_shear<3>(ShearScheme::sllod); }
TEST(Dynamics, AffineRemapMomentumConservedUnderShear2D) { check_momentum_under_shear<2>(ShearScheme::affine_remap); }
TEST(Dynamics, AffineRemapMomentumConservedUnderShear3D) { check_momentum_under_shear<3>(ShearScheme::affine_remap); }

// ---------------------------------------------------------------------------
// (d) A pair across the Lees-Edwards boundary.

// Box L = 10, offset delta = 3, shear rate gammadot = 0.05, k = 1, eta = 0.5.
// A (R = 0.5, "bottom") at (2, 0.2), B (R = 0.7, "top") at A + a2 + dr with
// a2 = (delta, L) and dr = n = (0.6, -0.8) in 2D, (0.48, -0.64, 0.6) in 3D:
// |dr| = 1, overlap 0.2. B meets A's upper image A' = A + a2, which streams
// with u_A + gammadot L e_x. True velocities u = du + gammadot y e_x:
//   du_A = (0.1, 0.2, 0.07), du_B = (-0.3, 0.05, -0.02),
//   v_BA' = u_B - (u_A + gammadot L e_x).
// 2D by hand: u_B = (-0.3 + 0.05*9.4, 0.05) = (0.17, 0.05),
// u_A' = (0.1 + 0.05*0.2 + 0.05*10, 0.2) = (0.61, 0.2), v = (-0.44, -0.15),
// vn = -0.264 + 0.12 = -0.144, |f| = 0.2 + 0.5*0.144 = 0.272,
// f_B = (0.1632, -0.2176) = -f_A.
// Wrong variants are far off: without the image's streaming velocity
// v = (0.06, -0.15), vn = +0.156, |f| = 0.122; with it of the opposite sign
// vn = +0.456, |f| = -0.028; with peculiar velocities only (no shear flow)
// v = (-0.4, -0.15), vn = -0.12, |f| = 0.26.
// Tolerance 1e-13 absolute: O(1) numbers and a handful of operations.
template <int D>
struct StraddlingPair {
  static constexpr double L = 10.0, delta = 3.0, gd = 0.05, k = 1.0, eta = 0.5;
  Vec<D> ra, rb, dua, dub, n;
  StraddlingPair() {
    ra[0] = 2.0;
    ra[1] = 0.2;
    dua[0] = 0.1;
    dua[1] = 0.2;
    dub[0] = -0.3;
    dub[1] = 0.05;
    if constexpr (D == 2) {
      n[0] = 0.6;
      n[1] = -0.8;
    } else {
      n[0] = 0.48;
      n[1] = -0.64;
      n[2] = 0.6;
      ra[2] = 4.0;
      dua[2] = 0.07;
      dub[2] = -0.02;
    }
    Vec<D> a2;
    a2[0] = delta;
    a2[1] = L;
    rb = ra + a2 + n;
  }
  // The hand value, from the definitions (true velocities and the image's
  // streaming velocity), not from the engine's formula.
  Vec<D> force_on_b() const {
    Vec<D> ua = dua, ub = dub;
    ua[0] += gd * ra[1];
    ub[0] += gd * rb[1];
    Vec<D> ua_image = ua;
    ua_image[0] += gd * L;  // image n_y = +1
    const double vn = dot(ub - ua_image, n);
    return (k * 0.2 - eta * vn) * n;
  }
  Particles<D> particles() const {
    Particles<D> p;
    p.resize(2);
    p.position = {ra, rb};
    p.velocity = {dua, dub};
    p.radius = {0.5, 0.7};
    p.species = {0, 1};
    p.tag = {0, 1};
    return p;
  }
};

template <int D>
void check_straddling_pair() {
  const StraddlingPair<D> s;
  const Vec<D> fb = s.force_on_b();
  if constexpr (D == 2) {
    EXPECT_NEAR(fb[0], 0.1632, 1e-13);
    EXPECT_NEAR(fb[1], -0.2176, 1e-13);
  }
  const SpringDashpot law{s.k, s.eta};
  // Directly: the pair list finds the pair through the image, the force uses
  // the true relative velocity.
  {
    Particles<D> p = s.particles();
    Box<D> box{s.L, s.delta};
    PairList<D> list(0.3, 1.4);
    list.build(p, box, 0.0);
    ASSERT_EQ(list.pair_count(), 1u);
    compute_forces(p, box, list, law, s.gd);
    for (int a = 0; a < D; ++a) {
      EXPECT_NEAR(p.force[1][a], fb[a], 1e-13) << "component " << a;
      EXPECT_NEAR(p.force[0][a], -fb[a], 1e-13) << "component " << a;
    }
  }
  // Through MdSystem, with the offset given as delta + L (the same lattice;
  // start() folds it) and positions given outside the cell: same forces.
  {
    Particles<D> p = s.particles();
    p.position[0][0] += s.L;      // A one period to the right
    p.position[1][0] -= 2 * s.L;  // B two periods to the left
    dynamics::MdParameters par;
    par.law = law;
    par.gammadot = s.gd;
    par.dt = 0.01;
    dynamics::MdSystem<D> sys(p, Box<D>{s.L, s.delta + s.L}, par);
    sys.start();
    const auto& q = sys.particles();
    const auto idx = q.index_of_tag();
    for (int a = 0; a < D; ++a) {
      EXPECT_NEAR(q.force[idx[1]][a], fb[a], 1e-13) << "component " << a;
      EXPECT_NEAR(q.force[idx[0]][a], -fb[a], 1e-13) << "component " << a;
    }
  }
}

TEST(Dynamics, DashpotAcrossShearBoundaryUsesTrueRelativeVelocity2D) { check_straddling_pair<2>(); }
TEST(Dynamics, DashpotAcrossShearBoundaryUsesTrueRelativeVelocity3D) { check_straddling_pair<3>(); }

// Lees-Edwards images co-move with the affine flow: with no forces (k = 0,
// eta = 0) and du = 0, every particle streams at gammadot y e_x and the box
// offset grows by gammadot L per unit time, so the separation of the
// straddling pair through its image, r_B - r_A (minimum image), deforms
// affinely like any other: dr(t) = dr(0) + gamma dr_y e_x, here
// (0.6 - 0.5 * 0.8, -0.8, ...), while the strain reaches 0.5 and the offset
// is folded at the pair-list rebuilds. Tolerance 1e-12: positions O(10)
// with ~1e-15 round-off per step over 100 steps (an offset lagging or
// leading the flow would give an error gammadot L t ~ 5).
template <int D>
void check_images_co_move(ShearScheme scheme) {
  const StraddlingPair<D> s;
  Particles<D> p = s.particles();
  for (auto& v : p.velocity) v = Vec<D>{};
  dynamics::MdParameters par;
  par.law = SpringDashpot{0.0, 0.0};
  par.gammadot = 0.1;
  par.dt = 0.05;
  par.scheme = scheme;
  dynamics::MdSystem<D> sys(p, Box<D>{s.L, s.delta}, par);
  sys.start();
  for (int k = 0; k < 100; ++k) sys.advance(false);
  ASSERT_NEAR(sys.strain(), 0.5, 1e-12);
  EXPECT_GT(sys.pair_list().builds(), 1);
  const auto& q = sys.particles();
  const auto idx = q.index_of_tag();
  const Vec<D> dr = sys.box().minimum_image(q.position[idx[1]] - q.position[idx[0]]);
  Vec<D> expect = s.n;
  expect[0] += sys.strain() * s.n[1];
  for (int a = 0; a < D; ++a) EXPECT_NEAR(dr[a], expect[a], 1e-12) << "component " << a;
  for (int a = 0; a < D; ++a) EXPECT_EQ(q.velocity[idx[0]][a], 0.0);
}

TEST(Dynamics, ImagesCoMoveWithAffineFlowSllod2D) { check_images_co_move<2>(ShearScheme::sllod); }
TEST(Dynamics, ImagesCoMoveWithAffineFlowSllod3D) { check_images_co_move<3>(ShearScheme::sllod); }
TEST(Dynamics, ImagesCoMoveWithAffineFlowAffineRemap2D) { check_images_co_move<2>(ShearScheme::affine_remap); }

// ---------------------------------------------------------------------------
// (e) SLLOD vs affine-remap.

template <int D>
std::vector<Vec<D>> sheared_velocities(const Particles<D>& p, const Box<D>& box, const SpringDashpot& law, double dt,
                                       double gd, ShearScheme scheme, int steps) {
  dynamics::MdParameters par;
  par.law = law;
  par.dt = dt;
  par.gammadot = gd;
  par.scheme = scheme;
  dynamics::MdSystem<D> s(p, box, par);
  s.start();
  for (int k = 0; k < steps; ++k) s.advance(false);
  return velocities_by_tag(s.particles());
}

template <int D>
double rms_difference(const std::vector<Vec<D>>& a, const std::vector<Vec<D>>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += norm2(a[i] - b[i]);
  return std::sqrt(s / double(a.size()));
}

// The two schemes differ by the term -gammadot du_y e_x in the velocity
// equation (and by O(gammadot dt^2) in the position update), so from the
// same state the difference of the nonaffine velocities after a fixed time
// is D(gammadot) = A gammadot + O(gammadot^2): for rates 1e-5 and 1e-4
// (gammadot t0 ~ 1.6e-6, 1.6e-5, the seed's regime) over 300 steps
// (~6 t_c) the ratio D(1e-4)/D(1e-5) must be ~10. Accepted: [8, 12.5], 10
// within 25%: the relative O(gammadot) correction is ~ the strain
// gammadot T <= 1.3e-3 times the chaotic amplification of the dense state
// over 6 t_c (measured ratios 9.5..10.5 over 20 seeds; a difference of
// O(gammadot^2), e.g. if the schemes only differed in the position update,
// would give ~100, and no difference or noise gives ~1).
// Elastic contacts (e = 1) for the comparison: with a dashpot the force
// jumps by eta |vn| at contact onset, so a contact that starts one step
// earlier in one run changes the velocities by ~eta |vn| dt / m; the
// difference between two runs is then not a smooth function of gammadot
// (measured ratios 0.4..100 with e = 0.7). The one-step test below covers
// the damped case.
// Also: the difference is small, |D| / rms|du| <= 2 gammadot T (the direct
// effect is gammadot T rms|du_y| = gammadot T rms|du| / sqrt(d); measured
// 0.47..0.53 over 20 seeds, the bound allows for amplification), and at
// gammadot = 0 the two schemes are the same trajectory, bit for bit.
template <int D>
void check_schemes_differ_at_first_order(double phi, std::uint64_t seed) {
  Box<D> box;
  const Particles<D> p = relaxed_state<D>(64, phi, 0.1, seed, box);
  const SpringDashpot elastic = SpringDashpot::from_restitution(1.0, 1.0);
  const double dt = SpringDashpot::from_restitution(1.0, 0.7).collision_time() / 50;
  const int steps = 300;
  double d[2];
  const double rates[2] = {1e-5, 1e-4};
  for (int k = 0; k < 2; ++k) {
    const auto vs = sheared_velocities<D>(p, box, elastic, dt, rates[k], ShearScheme::sllod, steps);
    const auto va = sheared_velocities<D>(p, box, elastic, dt, rates[k], ShearScheme::affine_remap, steps);
    d[k] = rms_difference(vs, va);
    double vrms = 0;
    for (const auto& v : vs) vrms += norm2(v);
    vrms = std::sqrt(vrms / double(vs.size()));
    EXPECT_GT(d[k], 0.0);
    EXPECT_LT(d[k], 2.0 * rates[k] * steps * dt * vrms) << "rate " << rates[k];
  }
  ::testing::Test::RecordProperty("scheme_difference_ratio", std::to_string(d[1] / d[0]));
  EXPECT_GT(d[1] / d[0], 8.0);
  EXPECT_LT(d[1] / d[0], 12.5);

  const SpringDashpot damped = SpringDashpot::from_restitution(1.0, 0.7);
  const auto v0s = sheared_velocities<D>(p, box, damped, dt, 0.0, ShearScheme::sllod, 100);
  const auto v0a = sheared_velocities<D>(p, box, damped, dt, 0.0, ShearScheme::affine_remap, 100);
  for (std::size_t i = 0; i < v0s.size(); ++i) EXPECT_EQ(v0s[i], v0a[i]) << "tag " << i;
}

TEST(Dynamics, SllodAndAffineRemapDifferAtFirstOrderInRate2D) { check_schemes_differ_at_first_order<2>(0.88, 3); }
TEST(Dynamics, SllodAndAffineRemapDifferAtFirstOrderInRate3D) { check_schemes_differ_at_first_order<3>(0.68, 3); }

// One step from the same state, with the dashpot (e = 0.7) and a large rate
// gammadot = 0.1: the SLLOD term subtracts gammadot (dt/2) du_y from du_x in
// each half kick, the positions of the two schemes differ only at
// O(gammadot dt^3 f), so du_sllod - du_affine = -gammadot (dt/2)
// (du_y(0) + du_y(dt)) e_x + (force differences). The force differences come
// from the dashpot seeing velocities that differ by gammadot dt/2 du_y,
// acting for dt/2: relative size ~ z eta dt / (2 m) ~ 5 * 0.16 * 0.045 / 2
// ~ 2% (measured 0.6% max over 20 states). Tolerance: the rms of
// (difference - prediction), all components, <= 5% of the rms prediction;
// a missing SLLOD term gives 100%, one applied once per step 50%.
template <int D>
void check_one_step_difference() {
  Box<D> box;
  const Particles<D> p = relaxed_state<D>(64, D == 2 ? 0.88 : 0.68, 0.1, 4, box);
  const SpringDashpot law = SpringDashpot::from_restitution(1.0, 0.7);
  const double dt = law.collision_time() / 50, gd = 0.1;
  const auto v_start = velocities_by_tag(p);
  const auto vs = sheared_velocities<D>(p, box, law, dt, gd, ShearScheme::sllod, 1);
  const auto va = sheared_velocities<D>(p, box, law, dt, gd, ShearScheme::affine_remap, 1);
  double err = 0, scale = 0;
  for (std::size_t t = 0; t < vs.size(); ++t) {
    Vec<D> predicted;
    predicted[0] = -gd * 0.5 * dt * (v_start[t][1] + vs[t][1]);
    err += norm2(vs[t] - va[t] - predicted);
    scale += norm2(predicted);
  }
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(std::sqrt(err / scale), 0.05);
}

TEST(Dynamics, SllodTermOverOneStep2D) { check_one_step_difference<2>(); }
TEST(Dynamics, SllodTermOverOneStep3D) { check_one_step_difference<3>(); }

// ---------------------------------------------------------------------------
// The Hertzian law in MD (contact.law = "hertz").

// Undamped head-on collision of R = 0.5 and R = 0.7 (m = 1 each, reduced
// mass mu = 1/2) at relative speed v0 along an oblique n, with the Hertz
// force F = K zeta^(3/2), K = k sqrt(R_eff). From mu zeta'' = -K zeta^(3/2)
// and energy conservation, mu v0^2 / 2 = (2/5) K zeta_max^(5/2), so
//   zeta_max = (5 mu v0^2 / (4 K))^(2/5),
//   t_c = 2 (zeta_max / v0) int_0^1 du / sqrt(1 - u^(5/2))
//       = (4/5) B(2/5, 1/2) zeta_max / v0 = 2.94328 zeta_max / v0
//       = 3.21807 (mu^2 / (K^2 v0))^(1/5)
// (the 2.94 of the Hertz contact time is the factor of zeta_max / v0).
// Measured: the contact duration, from the two times the overlap crosses
// zero (linear interpolation between steps), and the maximum overlap. With
// velocity Verlet at dt = t_c / 2000 the trajectory error is O(dt^2) and the
// interpolated crossings O(dt^2) too; the onset of the force, zeta^(3/2),
// is smooth enough that no O(dt) jump arises (unlike the dashpot's).
// Measured at t_c/2000: duration -1.3e-7, peak overlap -7.4e-8, outgoing
// speed -2.3e-9 relative, at both speeds and in 2D and 3D. Tolerances 1e-5
// (1e-6 for the speed), ~10x the measured; a wrong exponent or R_eff gives
// O(10%) and a missing sqrt(R_eff) 70%.
struct HertzCollision {
  double contact_time, max_overlap, speed_after;
};

template <int D>
HertzCollision hertz_collision(double v0, double dt_over_tc) {
  const double k = 1.0, reff = 0.5 * 0.7 / 1.2, mu = 0.5, K = k * std::sqrt(reff);
  const double zmax = std::pow(5.0 * mu * v0 * v0 / (4.0 * K), 0.4);
  const double tc = 0.8 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * zmax / v0;
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(k, 1.0);
  EXPECT_EQ(par.law.damping, 0.0);
  par.contact_law = ContactLawKind::hertz;
  par.dt = dt_over_tc * tc;
  const Vec<D> n = oblique_normal<D>();
  const double gap = 0.37 * v0 * par.dt;  // onset between two steps
  dynamics::MdSystem<D> s(head_on_pair<D>(gap, v0), Box<D>{20.0, 0.0}, par);
  s.start();
  const auto overlap = [&] {
    const auto& q = s.particles();
    const auto idx = q.index_of_tag();
    return 1.2 - std::sqrt(norm2(q.position[idx[1]] - q.position[idx[0]]));
  };
  double z_prev = overlap(), t_prev = s.time(), onset = -1, end = -1, zpeak = 0;
  const std::int64_t steps = std::int64_t(std::ceil((gap / v0 + 1.5 * tc) / par.dt));
  for (std::int64_t k_step = 0; k_step < steps && end < 0; ++k_step) {
    s.advance(false);
    const double z = overlap(), t = s.time();
    if (z_prev <= 0 && z > 0) onset = t_prev + (t - t_prev) * (-z_prev) / (z - z_prev);
    if (z_prev > 0 && z <= 0) end = t_prev + (t - t_prev) * z_prev / (z_prev - z);
    zpeak = std::max(zpeak, z);
    z_prev = z;
    t_prev = t;
  }
  EXPECT_GE(onset, 0.0) << "the pair never touched";
  EXPECT_GT(end, onset) << "the pair never separated";
  const auto& q = s.particles();
  const auto idx = q.index_of_tag();
  const double after = dot(q.velocity[idx[1]] - q.velocity[idx[0]], n);
  return {(end - onset) / tc, zpeak / zmax, after / v0};
}

template <int D>
void check_hertz_collision() {
  for (const double v0 : {0.01, 0.1}) {  // t_c scales as v0^(-1/5): both against the formula
    const HertzCollision h = hertz_collision<D>(v0, 1.0 / 2000);
    EXPECT_NEAR(h.contact_time, 1.0, 1e-5) << "v0 = " << v0;
    // The peak overlap is sampled at steps: within (v dt)^2-level of zeta_max
    // (its relative error is O((dt/t_c)^2) ~ 1e-6 at the peak).
    EXPECT_NEAR(h.max_overlap, 1.0, 1e-5) << "v0 = " << v0;
    // Elastic: the pair leaves at the speed it came (velocity Verlet's energy
    // error of one collision, O((dt/t_c)^2)).
    EXPECT_NEAR(h.speed_after, 1.0, 1e-6) << "v0 = " << v0;
    char text[64];
    std::snprintf(text, sizeof text, "%.3e %.3e %.3e", h.contact_time - 1.0, h.max_overlap - 1.0, h.speed_after - 1.0);
    ::testing::Test::RecordProperty("hertz_deviations_time_overlap_speed_v" + std::to_string(v0), text);
  }
  // Convergence in dt: at t_c / 200 (O(dt^2): ~100x the error at t_c / 2000)
  // the duration is within 1e-4, and closer at t_c / 2000.
  const HertzCollision coarse = hertz_collision<D>(0.1, 1.0 / 200), fine = hertz_collision<D>(0.1, 1.0 / 2000);
  EXPECT_NEAR(coarse.contact_time, 1.0, 1e-4);
  EXPECT_LE(std::abs(fine.contact_time - 1.0), std::abs(coarse.contact_time - 1.0));
}

TEST(Dynamics, HertzCollisionTimeMatchesAnalytic2D) { check_hertz_collision<2>(); }
TEST(Dynamics, HertzCollisionTimeMatchesAnalytic3D) { check_hertz_collision<3>(); }

// Energy conservation without damping under the Hertzian law: E = K + U with
// U = sum (2/5) k sqrt(R_eff) zeta^(5/2) (observe()), in the dense elastic
// states of energy_error, over 10 linear t_c at dt = t_c/50, /100 and /200 of
// the linear law (the Hertz contacts are softer there: zeta R_eff < 1).
// Velocity Verlet is second order for this force too (it is C^1 in zeta;
// its second derivative is continuous and its third is singular only at
// onset, zeta^(-1/2)), so the same bounds as the linear law's apply: below
// 5 (dt/t_c)^2 and a ratio of 4 within [2.5, 6.5] for halving dt (first
// order would give 2). Measured: 1.4e-4, 3.5e-5, 9e-6 (2D) and 1.5e-4,
// 3.3e-5, 9e-6 (3D), i.e. C ~ 0.35 and ratios 3.7-4.5.
TEST(Dynamics, HertzElasticEnergyConservedAtSecondOrder2D) { check_energy<2>(64, 0.86, 5, ContactLawKind::hertz); }
TEST(Dynamics, HertzElasticEnergyConservedAtSecondOrder3D) { check_energy<3>(64, 0.66, 5, ContactLawKind::hertz); }

}  // namespace
}  // namespace granflow
