// The three minimisers from one state reach the same minimum: jammed
// packings of harmonic disks (2D) and spheres (3D) in a periodic box.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "minimiser.hpp"
#include "fixtures/harmonic_spheres.hpp"
#include "fixtures/packing.hpp"

using namespace granflow::minimisation;
using landscape::HarmonicSpheres;

namespace {

struct Case {
  int d;
  std::size_t n;
  double phi;
  std::uint64_t seed;
};

// Smallest Hessian eigenvalue once the d translations (eigenvalue 0) are set aside.
double smallest_stiffness(const HarmonicSpheres& o, const std::vector<double>& x, int d) {
  const std::size_t m = x.size();
  const std::vector<double> h = o.hessian(x);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> hm(h.data(), m, m);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(hm, Eigen::EigenvaluesOnly).eigenvalues();
  for (int k = 0; k < d; ++k) EXPECT_LT(std::abs(ev[k]), 1e-9) << "translation mode " << k;
  return ev[d];
}

class Agreement : public ::testing::TestWithParam<Case> {};

}  // namespace

// From a minimum x* found by FIRE, a small random displacement (no contact
// opens or closes, no instability), then each minimiser. At a converged
// point |F|_2 <= sqrt(N) tol, and in the basin F ~ -H (x - x*), so away from
// translations |x - x*|_2 <= sqrt(N) tol / lambda_min and two results differ
// by at most 2 sqrt(N) tol / lambda_min (after removing their mean
// displacement: every minimiser conserves the centre of mass up to
// round-off, the translations are free). Valid without rattlers, whose
// positions are free too: the test asserts there are none.
TEST_P(Agreement, ThreeMinimisersReachTheSameMinimum) {
  const Case c = GetParam();
  auto [objective, x] = landscape::random_packing(c.d, c.n, c.phi, c.seed);
  MinimiserSettings settings;
  const MinimiserResult relax = make_minimiser("fire")->minimise(objective, x, settings);
  ASSERT_EQ(relax.status, Status::converged);
  const std::vector<double> minimum = x;
  const auto z = objective.contact_numbers(minimum);
  for (std::size_t i = 0; i < z.size(); ++i) ASSERT_GE(z[i], c.d + 1) << "particle " << i << " is a rattler";
  const double lambda_min = smallest_stiffness(objective, minimum, c.d);
  ASSERT_GT(lambda_min, 1e-6);
  const double tol = settings.convergence.tolerance;
  const double bound = 2 * std::sqrt(double(c.n)) * tol / lambda_min;

  landscape::SplitMix64 rng(c.seed + 1);
  std::vector<double> start = minimum;
  for (double& v : start) v += 1e-3 * (rng.uniform() - 0.5);

  std::vector<std::vector<double>> results;
  std::vector<double> energies;
  for (auto name : kMinimiserNames) {
    std::vector<double> y = start;
    const MinimiserResult r = make_minimiser(name)->minimise(objective, y, settings);
    std::cout << "[counts] packing-" << c.d << "d-N" << c.n << " " << name << ": " << to_string(r.status) << ", "
              << r.iterations << " iterations, " << r.force_evaluations << " force evaluations, U " << r.energy
              << ", lambda_min " << lambda_min << ", bound " << bound << "\n";
    ASSERT_EQ(r.status, Status::converged) << name;
    results.push_back(y);
    energies.push_back(r.energy);
  }
  results.push_back(minimum);
  energies.push_back(relax.energy);
  for (std::size_t a = 0; a < results.size(); ++a)
    for (std::size_t b = a + 1; b < results.size(); ++b) {
      EXPECT_LE(std::abs(energies[a] - energies[b]), 1e-10 * std::max(energies[a], energies[b])) << a << " vs " << b;
      std::vector<double> mean(c.d, 0.0);
      for (std::size_t k = 0; k < start.size(); ++k) mean[k % c.d] += (results[a][k] - results[b][k]) / double(c.n);
      double diff2 = 0;
      for (std::size_t k = 0; k < start.size(); ++k) {
        const double e = results[a][k] - results[b][k] - mean[k % c.d];
        diff2 += e * e;
      }
      EXPECT_LE(std::sqrt(diff2), bound) << a << " vs " << b;
    }
  // The forces sum to zero, so no minimiser moves the centre of mass.
  for (std::size_t a = 0; a + 1 < results.size(); ++a) {
    std::vector<double> shift(c.d, 0.0);
    for (std::size_t k = 0; k < start.size(); ++k) shift[k % c.d] += (results[a][k] - start[k]) / double(c.n);
    for (int k = 0; k < c.d; ++k)
      EXPECT_LT(std::abs(shift[k]), 1e-12) << kMinimiserNames[a] << " moved the centre of mass";
  }
}

INSTANTIATE_TEST_SUITE_P(Packings, Agreement, ::testing::Values(Case{2, 32, 0.90, 11}, Case{3, 48, 0.72, 5}),
                         [](const auto& info) { return std::to_string(info.param.d) + "d"; });
