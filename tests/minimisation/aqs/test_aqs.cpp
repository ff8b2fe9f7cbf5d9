// The AQS state (minimisation/aqs/aqs_system.hpp) on cases with known answers.
//  - An affine strain step of a compressed perfect crystal (triangular in 2D,
//    FCC in 3D) changes U and sigma by the analytic amounts: the sums over
//    its bonds of k zeta^2 / 2 and -(b_x f_y + b_y f_x) / 2V with each bond
//    vector mapped b -> b + gamma b_y e_x. The crystal is a Bravais lattice,
//    so it stays in equilibrium: the minimiser has nothing to do.
//  - From one disordered state the three minimisers reach the same minimum:
//    energy within 1e-10 relative, positions within 2 sqrt(N) tol / lambda,
//    lambda = 1e-3 k_s a lower bound of the smallest nonzero Hessian
//    eigenvalue of these jammed packings (the minimisers' own tests measure
//    ~1e-2 on packings of this size); rattlers excluded by comparing the
//    particles with contacts only.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <vector>

#include "minimisation/aqs/aqs_system.hpp"
#include "minimisation/fire.hpp"
#include "minimisation/minimiser.hpp"
#include "packing.hpp"

namespace granflow {
namespace {

// A crystal: positions, and every bond once as a lattice vector b.
template <int D>
struct Crystal {
  Particles<D> p;
  double L = 0;
  std::vector<Vec<D>> bonds;  // one per bond (pair), unstrained
};

// 2D: nx x ny rows, row spacing L/ny, every other row shifted by half a
// spacing: a triangular lattice up to the small distortion that makes it
// periodic in a square box (ny / nx ~ 2 / sqrt 3). Each disk has 6 bonds.
Crystal<2> triangular(int nx, int ny, double spacing) {
  Crystal<2> c;
  c.L = nx * spacing;
  const double h = c.L / ny;
  c.p.resize(std::size_t(nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int t = j * nx + i;
      c.p.tag[t] = t;
      c.p.species[t] = 0;
      c.p.radius[t] = 0.5;
      c.p.position[t][0] = (i + 0.5 * (j % 2)) * spacing;
      c.p.position[t][1] = (j + 0.5) * h;
    }
  for (int t = 0; t < nx * ny; ++t) {  // 3 of each disk's 6 bonds
    c.bonds.push_back(Vec<2>{{spacing, 0.0}});
    c.bonds.push_back(Vec<2>{{0.5 * spacing, h}});
    c.bonds.push_back(Vec<2>{{-0.5 * spacing, h}});
  }
  return c;
}

// 3D: n^3 conventional FCC cells of side a; 12 bonds per particle at a/sqrt2.
Crystal<3> fcc(int n, double a) {
  Crystal<3> c;
  c.L = n * a;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  int t = 0;
  c.p.resize(std::size_t(4 * n * n * n));
  for (int x = 0; x < n; ++x)
    for (int y = 0; y < n; ++y)
      for (int z = 0; z < n; ++z)
        for (const auto& b : basis) {
          c.p.tag[t] = t;
          c.p.species[t] = 0;
          c.p.radius[t] = 0.5;
          c.p.position[t] = Vec<3>{{(x + b[0] + 0.25) * a, (y + b[1] + 0.25) * a, (z + b[2] + 0.25) * a}};
          ++t;
        }
  // The 6 of the 12 neighbour vectors with a positive first nonzero component.
  const double h = 0.5 * a;
  const Vec<3> half[6] = {{{h, h, 0}}, {{h, -h, 0}}, {{h, 0, h}}, {{h, 0, -h}}, {{0, h, h}}, {{0, h, -h}}};
  for (int k = 0; k < t; ++k)
    for (const auto& v : half) c.bonds.push_back(v);
  return c;
}

template <int D>
struct Analytic {
  double energy = 0, shear_stress = 0;
};

// U and sigma of the crystal under affine strain gamma, bond by bond.
template <int D>
Analytic<D> analytic(const Crystal<D>& c, double gamma) {
  Analytic<D> a;
  double pxy = 0;
  for (Vec<D> b : c.bonds) {
    b[0] += gamma * b[1];
    const double r = std::sqrt(norm2(b)), zeta = 1.0 - r;  // R_i + R_j = 1
    if (!(zeta > 0)) continue;
    a.energy += 0.5 * zeta * zeta;
    pxy += b[0] * b[1] * zeta / r;  // b_x f_y = b_y f_x, f = k zeta b / r
  }
  a.shear_stress = -pxy / std::pow(c.L, D);
  return a;
}

template <int D>
void affine_step_of_crystal(const Crystal<D>& c) {
  aqs::AqsSystem<D> s(c.p, Box<D>{c.L, 0.0}, 0.2, Harmonic{1.0});
  s.start();
  const auto unstrained = analytic(c, 0.0);
  ASSERT_GT(unstrained.energy, 0.0) << "the crystal must be compressed";
  EXPECT_NEAR(s.sums().energy, unstrained.energy, 1e-12 * unstrained.energy);
  EXPECT_EQ(s.sums().contacts, std::int64_t(c.bonds.size()));
  double gamma = 0;
  for (double dgamma : {1e-4, 1e-3, -3e-3}) {
    const double u_before = s.observe(false).potential_energy, sigma_before = s.observe(false).shear_stress;
    s.apply_strain(dgamma);
    gamma += dgamma;
    auto minimiser = minimisation::make_minimiser("fire");
    minimisation::MinimiserSettings settings;
    const auto r = s.minimise(*minimiser, settings);
    ASSERT_EQ(r.status, minimisation::Status::converged);
    EXPECT_LE(r.iterations, 1) << "a Bravais lattice stays in equilibrium under affine shear";
    const auto want = analytic(c, gamma);
    const StateObservables o = s.observe(false);
    const double du_want = want.energy - analytic(c, gamma - dgamma).energy;
    EXPECT_NEAR(o.potential_energy - u_before, du_want, 1e-9 * std::abs(du_want) + 1e-13 * want.energy) << gamma;
    EXPECT_NEAR(o.potential_energy, want.energy, 1e-12 * want.energy) << gamma;
    const double scale = std::abs(analytic(c, 1e-3).shear_stress);
    EXPECT_NEAR(o.shear_stress, want.shear_stress, 1e-10 * scale) << gamma;
    EXPECT_NEAR(o.shear_stress - sigma_before, want.shear_stress - analytic(c, gamma - dgamma).shear_stress,
                1e-8 * scale)
        << gamma;
  }
  // Shearing forward loads the crystal: sigma > 0 for gamma > 0.
  EXPECT_GT(analytic(c, 1e-3).shear_stress, 0.0);
}

TEST(Aqs, AffineStepOfTriangularCrystal2D) { affine_step_of_crystal(triangular(26, 30, 0.9)); }
TEST(Aqs, AffineStepOfFccCrystal3D) { affine_step_of_crystal(fcc(4, 1.25)); }

template <int D>
void minimisers_agree(int n, double phi) {
  Box<D> box{box_length_for<D>(n, 1.4, phi), 0.0};
  const Particles<D> start = random_mixture<D>(n, 1.4, box, 21);
  minimisation::MinimiserSettings settings;
  settings.max_force_evaluations = 5000000;
  std::vector<double> energy;
  std::vector<std::vector<Vec<D>>> position;
  std::vector<std::int64_t> contacts;
  aqs::AqsSystem<D> reference(start, box, 0.2, Harmonic{1.0});
  reference.start();
  // A common start: a minimum, then a small strain step (no instability at this size, checked below).
  ASSERT_EQ(reference.minimise(*minimisation::make_minimiser("fire"), settings).status,
            minimisation::Status::converged);
  reference.apply_strain(1e-5);
  for (const char* name : {"fire", "lbfgs", "gradient-flow"}) {
    aqs::AqsSystem<D> s = reference;
    const auto r = s.minimise(*minimisation::make_minimiser(name), settings);
    ASSERT_EQ(r.status, minimisation::Status::converged) << name;
    EXPECT_LE(r.max_force, settings.convergence.tolerance) << name;
    energy.push_back(s.observe(false).potential_energy);
    position.push_back(s.positions_by_tag());
    contacts.push_back(s.sums().contacts);
  }
  // Rattlers (fewer than d + 1 contacts) may rest anywhere in their cages.
  const std::vector<Vec<D>>& r0 = position[0];
  std::vector<int> z(r0.size(), 0);
  const auto radius = [&](std::size_t t) { return t % 2 ? 0.7 : 0.5; };
  for (std::size_t i = 0; i < r0.size(); ++i)
    for (std::size_t j = i + 1; j < r0.size(); ++j)
      if (std::sqrt(norm2(reference.box().minimum_image(r0[i] - r0[j]))) < radius(i) + radius(j)) ++z[i], ++z[j];
  const double bound = 2 * std::sqrt(double(n)) * settings.convergence.tolerance / 1e-3;
  for (std::size_t k = 1; k < energy.size(); ++k) {
    EXPECT_NEAR(energy[k], energy[0], 1e-10 * energy[0]) << k;
    EXPECT_EQ(contacts[k], contacts[0]) << k;
    double worst = 0;
    std::size_t compared = 0;
    for (std::size_t t = 0; t < r0.size(); ++t) {
      if (z[t] < D + 1) continue;
      ++compared;
      worst = std::max(worst, std::sqrt(norm2(reference.box().minimum_image(position[k][t] - r0[t]))));
    }
    EXPECT_GT(compared, r0.size() / 2);
    EXPECT_LT(worst, bound) << k;
  }
}

TEST(Aqs, ThreeMinimisersReachTheSameMinimum2D) { minimisers_agree<2>(64, 0.88); }
TEST(Aqs, ThreeMinimisersReachTheSameMinimum3D) { minimisers_agree<3>(64, 0.68); }

// AQS by FIRE on a team of two threads gives the bits of one thread: the
// team's passes (update, packing, force pass, reductions, rebuild test and
// rebuilds) and the team-size choice, which may run a minimisation on a
// team and go on alone after its probe. A random start (rebuilds in the
// first minimisation), then strain steps of 1e-3 (events at this size).
// N = 1024: 8 summation blocks, so both threads hold several.
struct AqsTrace {
  std::vector<double> energy, stress;
  std::vector<std::int64_t> evaluations;
  std::vector<Vec<3>> position;
};

AqsTrace aqs_trace(int threads, minimisation::Fire::TeamPolicy policy, int steps) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  Box<3> box{box_length_for<3>(1024, 1.4, 0.66), 0.0};
  aqs::AqsSystem<3> s(random_mixture<3>(1024, 1.4, box, 5), box, 0.2, Harmonic{1.0});
  s.start();
  minimisation::Fire fire;
  fire.team_policy(policy);
  minimisation::MinimiserSettings settings;
  AqsTrace t;
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) s.apply_strain(1e-3);
    const auto r = s.minimise(fire, settings);
    EXPECT_EQ(r.status, minimisation::Status::converged) << k;
    const StateObservables o = s.observe(false);
    t.energy.push_back(o.potential_energy);
    t.stress.push_back(o.shear_stress);
    t.evaluations.push_back(r.force_evaluations);
  }
  t.position = s.positions_by_tag();
  omp_set_num_threads(saved);
  return t;
}

void expect_same_bits(const AqsTrace& a, const AqsTrace& b) {
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.energy, b.energy);  // operator== on doubles: bitwise here
  EXPECT_EQ(a.stress, b.stress);
  ASSERT_EQ(a.position.size(), b.position.size());
  std::size_t differ = 0;
  for (std::size_t t = 0; t < a.position.size(); ++t)
    for (int m = 0; m < 3; ++m) differ += a.position[t][m] != b.position[t][m];
  EXPECT_EQ(differ, 0u);
}

TEST(AqsThreads, FireTeamOfTwoGivesTheBitsOfOne) {
  using Policy = minimisation::Fire::TeamPolicy;
  const AqsTrace one = aqs_trace(1, Policy::full, 4);
  expect_same_bits(one, aqs_trace(2, Policy::full, 4));
  // A team that goes on alone from its probe step, in every minimisation.
  expect_same_bits(one, aqs_trace(2, Policy::full_then_alone, 4));
  // The chosen size (the first two runs time both sizes).
  expect_same_bits(one, aqs_trace(2, Policy::chosen, 4));
}

// Minimisations shorter than the team's probe step are not timed for the
// team-size choice: on an already minimised state the first (one
// evaluation, on a team that must first start its threads) would otherwise
// make one thread look faster than two.
TEST(AqsThreads, ShortMinimisationsLeaveTheTeamSizeOpen) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  Box<3> box{box_length_for<3>(1024, 1.4, 0.66), 0.0};
  aqs::AqsSystem<3> s(random_mixture<3>(1024, 1.4, box, 5), box, 0.2, Harmonic{1.0});
  s.start();
  minimisation::MinimiserSettings settings;
  minimisation::Fire first;
  s.minimise(first, settings);
  minimisation::Fire fire;
  for (int k = 0; k < 3; ++k) EXPECT_LT(s.minimise(fire, settings).force_evaluations, 48) << k;
  EXPECT_EQ(fire.team_size(2), 2);
  omp_set_num_threads(saved);
}

// A non-finite position found at a pair-list rebuild is the engine's
// NonFiniteError (exit code 4 at the CLI), not a generic exception.
TEST(Aqs, NonFinitePositionAtARebuildIsNonFiniteError) {
  Box<3> box{box_length_for<3>(64, 1.4, 0.66), 0.0};
  Particles<3> p = random_mixture<3>(64, 1.4, box, 3);
  p.position[5][1] = std::numeric_limits<double>::quiet_NaN();
  aqs::AqsSystem<3> s(p, box, 0.2, Harmonic{1.0});
  EXPECT_THROW(s.start(), NonFiniteError);
}

}  // namespace
}  // namespace granflow
