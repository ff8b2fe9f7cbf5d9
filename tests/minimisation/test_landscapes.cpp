// Each minimiser on landscapes with a known minimum: a quadratic bowl and
// small clusters of overlapping harmonic disks and spheres in open space.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "minimiser.hpp"
#include "fixtures/harmonic_spheres.hpp"
#include "fixtures/quadratic_bowl.hpp"

using namespace granflow::minimisation;
using landscape::HarmonicSpheres;
using landscape::QuadraticBowl;

namespace {

class Landscapes : public ::testing::TestWithParam<std::string_view> {
 protected:
  MinimiserResult run(const char* landscape, Objective& objective, std::vector<double>& x) {
    const MinimiserResult r = make_minimiser(GetParam())->minimise(objective, x, settings);
    std::cout << "[counts] " << landscape << " " << GetParam() << ": " << to_string(r.status) << ", " << r.iterations
              << " iterations, " << r.force_evaluations << " force evaluations, residual " << r.residual << "\n";
    EXPECT_EQ(r.status, Status::converged);
    EXPECT_LE(r.residual, settings.convergence.tolerance);
    EXPECT_GT(r.iterations, 0);  // no start here is a minimum already
    EXPECT_GT(r.force_evaluations, 0);
    return r;
  }
  MinimiserSettings settings;
};

double distance(const std::vector<double>& x, int d, int i, int j) {
  double r2 = 0;
  for (int a = 0; a < d; ++a) r2 += (x[d * i + a] - x[d * j + a]) * (x[d * i + a] - x[d * j + a]);
  return std::sqrt(r2);
}

std::vector<double> centroid(const std::vector<double>& x, int d) {
  std::vector<double> c(d, 0.0);
  const std::size_t n = x.size() / d;
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < d; ++a) c[a] += x[d * i + a] / double(n);
  return c;
}

// Cluster of n_p equal spheres (radius 0.5) placed at `start`, all pairs
// overlapping with the same distance: by symmetry every pair ends at one
// distance r, at or just beyond contact. Converged means each particle's
// force, a sum of k zeta along its contacts, is at most tol, hence
// zeta <= tol for every contact and r >= 1 - tol. r > 1 (all contacts
// open, U = 0) is a minimum too: inertia (FIRE) may stop there, and an
// L-BFGS line search may probe far out and find F = 0 (it can jump across
// basins); gradient flow follows the true path, which approaches contact
// from inside.
void expect_symmetric_expansion(const std::vector<double>& x, const std::vector<double>& start, int d, double tol,
                                std::string_view minimiser) {
  const int n = int(x.size()) / d;
  const double r01 = distance(x, d, 0, 1);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) EXPECT_NEAR(distance(x, d, i, j), r01, 1e-12) << i << "-" << j;
  EXPECT_GE(r01, 1.0 - tol);
  // The flow's result is a point CVODE evaluated near the path, within a
  // few local-error tolerances (threshold / stiffness = 1e-12) of it.
  if (minimiser == "gradient-flow") {
    EXPECT_LE(r01, 1.0 + 1e-9);
  }
  // FIRE's capped steps (0.1 per particle) overshoot by at most one step each.
  if (minimiser == "fire") {
    EXPECT_LE(r01, 1.0 + 0.2);
  }
  const auto c = centroid(x, d), c0 = centroid(start, d);
  for (int a = 0; a < d; ++a) EXPECT_NEAR(c[a], c0[a], 1e-12);  // forces sum to zero
}

}  // namespace

TEST_P(Landscapes, QuadraticBowlConditionNumber100) {
  // 12 coordinates as 4 particles in 3D, eigenvalues 1 .. 100. Each
  // component |F_k| = lambda_k |x_k - c_k| <= |F_i| <= tol, so
  // |x_k - c_k| <= tol / lambda_min = tol.
  auto bowl = QuadraticBowl::with_condition_number(12, 3, 100);
  settings.gradient_flow.stiffness = 100;  // lambda_max
  std::vector<double> x(12, 2.0);
  const auto r = run("bowl-kappa-100", bowl, x);
  for (std::size_t k = 0; k < x.size(); ++k)
    EXPECT_LE(std::abs(x[k] - bowl.centre()[k]), settings.convergence.tolerance);
  EXPECT_LE(r.energy, 0.5 * 12 * 1e-22);  // U = sum F_k^2 / (2 lambda_k) <= 12 tol^2 / 2
}

TEST_P(Landscapes, QuadraticBowlConditionNumber10000) {
  auto bowl = QuadraticBowl::with_condition_number(12, 1, 1e4);
  settings.gradient_flow.stiffness = 1e4;
  // Semi-implicit Euler is stable for dt < 2 / sqrt(lambda_max) = 0.02.
  settings.fire.dt_start = 0.005;
  settings.fire.dt_max = 0.015;
  std::vector<double> x(12, -1.0);
  run("bowl-kappa-1e4", bowl, x);
  for (std::size_t k = 0; k < x.size(); ++k)
    EXPECT_LE(std::abs(x[k] - bowl.centre()[k]), settings.convergence.tolerance);
}

TEST_P(Landscapes, DimerOfDisksMovesApartUntilTouching) {
  // Two disks of radius 0.5 at distance 0.8 along (0.6, 0.8).
  HarmonicSpheres dimer(2, {0.5, 0.5});
  const std::vector<double> start{1.0, 1.0, 1.0 + 0.48, 1.0 + 0.64};
  std::vector<double> x = start;
  run("dimer-2d", dimer, x);
  expect_symmetric_expansion(x, start, 2, settings.convergence.tolerance, GetParam());
  // The separation keeps its direction.
  EXPECT_NEAR((x[3] - x[1]) / (x[2] - x[0]), 0.8 / 0.6, 1e-12);
}

TEST_P(Landscapes, DimerOfSpheres) {
  HarmonicSpheres dimer(3, {0.5, 0.5});
  const std::vector<double> start{0, 0, 0, 0.8 * 0.36, 0.8 * 0.48, 0.8 * 0.8};
  std::vector<double> x = start;
  run("dimer-3d", dimer, x);
  expect_symmetric_expansion(x, start, 3, settings.convergence.tolerance, GetParam());
}

TEST_P(Landscapes, TrimerOfDisks) {
  // Equilateral triangle of side 0.9: it expands to side 1, staying equilateral.
  HarmonicSpheres trimer(2, {0.5, 0.5, 0.5});
  const double s = 0.9;
  const std::vector<double> start{0, 0, s, 0, 0.5 * s, s * std::sqrt(3.0) / 2};
  std::vector<double> x = start;
  run("trimer-2d", trimer, x);
  expect_symmetric_expansion(x, start, 2, settings.convergence.tolerance, GetParam());
}

TEST_P(Landscapes, TetramerOfSpheres) {
  // Regular tetrahedron of side 0.9 (alternate corners of a cube of side 0.9/sqrt 2).
  HarmonicSpheres tetramer(3, {0.5, 0.5, 0.5, 0.5});
  const double a = 0.9 / std::sqrt(2.0);
  const std::vector<double> start{0, 0, 0, a, a, 0, a, 0, a, 0, a, a};
  std::vector<double> x = start;
  run("tetramer-3d", tetramer, x);
  expect_symmetric_expansion(x, start, 3, settings.convergence.tolerance, GetParam());
}

INSTANTIATE_TEST_SUITE_P(AllMinimisers, Landscapes, ::testing::ValuesIn(kMinimiserNames), [](const auto& info) {
  std::string s(info.param);
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
});
