// Statuses, budgets, counts and the "last evaluation is at the returned x"
// contract, for each minimiser.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

#include "minimiser.hpp"
#include "probe.hpp"
#include "fixtures/packing.hpp"
#include "fixtures/quadratic_bowl.hpp"

using namespace granflow::minimisation;
using landscape::Probe;

namespace {

class Statuses : public ::testing::TestWithParam<std::string_view> {
 protected:
  // A random (unrelaxed) packing of 32 disks: far from any minimum.
  landscape::RandomPacking packing = landscape::random_packing(2, 32, 0.9, 3);
  MinimiserSettings settings;

  MinimiserResult minimise(Objective& o, std::vector<double>& x) {
    return make_minimiser(GetParam())->minimise(o, x, settings);
  }
};

// The result describes the returned x and the probe saw x last.
void expect_contract(const Probe& probe, const std::vector<double>& x, const MinimiserResult& r) {
  EXPECT_EQ(probe.last_x, x) << "the last evaluation was not at the returned x";
  EXPECT_EQ(probe.last_energy, r.energy);
  EXPECT_EQ(probe.calls, r.force_evaluations);
}

}  // namespace

TEST_P(Statuses, ConvergedReportsCountsAndTheReturnedState) {
  Probe probe(packing.objective);
  const MinimiserResult r = minimise(probe, packing.x);
  ASSERT_EQ(r.status, Status::converged);
  expect_contract(probe, packing.x, r);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GE(r.force_evaluations, r.iterations / 2);  // L-BFGS counts descents, others steps
  EXPECT_LE(r.residual, settings.convergence.tolerance);
  EXPECT_EQ(r.residual, r.max_force);
  EXPECT_LE(r.max_force, r.force_norm);
  EXPECT_GT(r.energy, 0);  // phi = 0.9 is above jamming: no zero-energy state
  std::cout << "[counts] random-packing-2d-N32 " << GetParam() << ": " << r.iterations << " iterations, "
            << r.force_evaluations << " force evaluations\n";
}

TEST_P(Statuses, AStartThatPassesNeedsNoIteration) {
  auto bowl = landscape::QuadraticBowl::with_condition_number(6, 3, 10);
  std::vector<double> x = bowl.centre();
  const MinimiserResult r = make_minimiser(GetParam())->minimise(bowl, x, settings);
  EXPECT_EQ(r.status, Status::converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.force_evaluations, 1);
  EXPECT_EQ(x, bowl.centre());
}

TEST_P(Statuses, IterationBudget) {
  settings.max_iterations = 3;
  Probe probe(packing.objective);
  const MinimiserResult r = minimise(probe, packing.x);
  EXPECT_EQ(r.status, Status::max_iterations);
  EXPECT_LE(r.iterations, 3);
  EXPECT_GT(r.residual, settings.convergence.tolerance);
  expect_contract(probe, packing.x, r);
}

TEST_P(Statuses, ForceEvaluationBudget) {
  settings.max_force_evaluations = 5;
  Probe probe(packing.objective);
  const MinimiserResult r = minimise(probe, packing.x);
  EXPECT_EQ(r.status, Status::max_iterations);
  // Gradient flow evaluates once more at its last step end (the contract).
  EXPECT_LE(r.force_evaluations, 6);
  expect_contract(probe, packing.x, r);
}

// A stop request (the drivers pass SIGINT's flag): the interrupt answers
// yes from its fourth question on; FIRE asks once a step, the others once
// an evaluation. Two threads, so FIRE's team must agree on the answer.
int interrupt_questions = 0;
bool yes_from_the_fourth() { return ++interrupt_questions > 3; }

TEST_P(Statuses, AnInterruptEndsTheRunSoon) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  interrupt_questions = 0;
  settings.interrupt = yes_from_the_fourth;
  Probe probe(packing.objective);
  const MinimiserResult r = minimise(probe, packing.x);
  omp_set_num_threads(threads);
  EXPECT_EQ(r.status, Status::interrupted);
  EXPECT_GE(interrupt_questions, 4);
  EXPECT_LE(r.force_evaluations, 8);
  EXPECT_GT(r.residual, settings.convergence.tolerance);
  expect_contract(probe, packing.x, r);
}

TEST_P(Statuses, NonFiniteEnergyFromTheFourthEvaluation) {
  Probe probe(packing.objective, Probe::Fault::energy, 4);
  const MinimiserResult r = minimise(probe, packing.x);
  EXPECT_EQ(r.status, Status::non_finite);
  EXPECT_EQ(r.force_evaluations, 4);
  EXPECT_TRUE(std::isnan(r.energy));
}

TEST_P(Statuses, NonFiniteForceFromTheFourthEvaluation) {
  Probe probe(packing.objective, Probe::Fault::force, 4);
  const MinimiserResult r = minimise(probe, packing.x);
  EXPECT_EQ(r.status, Status::non_finite);
  EXPECT_EQ(r.force_evaluations, 4);
}

TEST_P(Statuses, NonFiniteAtTheStart) {
  Probe probe(packing.objective, Probe::Fault::energy, 1);
  const std::vector<double> start = packing.x;
  const MinimiserResult r = minimise(probe, packing.x);
  EXPECT_EQ(r.status, Status::non_finite);
  EXPECT_EQ(r.force_evaluations, 1);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(packing.x, start);
}

TEST_P(Statuses, RelativeTolerance) {
  // max_i |F_i| <= 1e-9 <|f_ij|>: the objective's scale at the returned x.
  settings.convergence.kind = ToleranceKind::relative;
  settings.convergence.tolerance = 1e-9;
  const MinimiserResult r = minimise(packing.objective, packing.x);
  ASSERT_EQ(r.status, Status::converged);
  const double scale = packing.objective.force_scale().value();
  EXPECT_GT(scale, 0);
  EXPECT_LE(r.residual, 1e-9 * scale);
  EXPECT_GT(r.residual, 1e-11 * scale);  // it stopped at the test, not far below it
}

TEST_P(Statuses, TwoNormMeasure) {
  // LAMMPS's ftol form: |F|_2 of the whole vector.
  settings.convergence.measure = ForceMeasure::two_norm;
  settings.convergence.tolerance = 1e-10;
  const MinimiserResult r = minimise(packing.objective, packing.x);
  ASSERT_EQ(r.status, Status::converged);
  EXPECT_EQ(r.residual, r.force_norm);
  EXPECT_LE(r.force_norm, 1e-10);
}

TEST_P(Statuses, ObjectiveExceptionsReachTheCaller) {
  struct Throws final : Objective {
    std::size_t particles() const override { return 2; }
    int dimension() const override { return 2; }
    double evaluate(std::span<const double>, std::span<double>) override {
      if (++calls == 3) throw std::domain_error("particle 7 has a runaway position");
      return 1.0 + calls;  // nonzero force below keeps every minimiser going
    }
    int calls = 0;
  };
  struct Wrap final : Objective {
    Throws t;
    std::size_t particles() const override { return 2; }
    int dimension() const override { return 2; }
    double evaluate(std::span<const double> x, std::span<double> f) override {
      for (std::size_t k = 0; k < x.size(); ++k) f[k] = -x[k];
      double u = 0;
      for (double v : x) u += 0.5 * v * v;
      t.evaluate(x, f);
      return u;
    }
  } o;
  std::vector<double> x{1, 2, 3, 4};
  EXPECT_THROW(minimise(o, x), std::domain_error);
}

TEST_P(Statuses, AForceThatFlipsEveryEvaluationStalls) {
  // F = (-1)^k (1, 1) at the k-th evaluation, U constant: no descent is
  // possible, every FIRE step is uphill (P < 0), NLopt's line search and
  // CVODE's error test fail.
  struct Flipping final : Objective {
    std::size_t particles() const override { return 1; }
    int dimension() const override { return 2; }
    double evaluate(std::span<const double>, std::span<double> f) override {
      const double s = (calls++ % 2 == 0) ? 1.0 : -1.0;
      f[0] = f[1] = s;
      return 1.0;
    }
    int calls = 0;
  } flipping;
  settings.fire.max_uphill = 50;
  Probe probe(flipping);
  std::vector<double> x{0.0, 0.0};
  const MinimiserResult r = minimise(probe, x);
  EXPECT_EQ(r.status, Status::stalled) << to_string(r.status);
  expect_contract(probe, x, r);
}

INSTANTIATE_TEST_SUITE_P(AllMinimisers, Statuses, ::testing::ValuesIn(kMinimiserNames), [](const auto& info) {
  std::string s(info.param);
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
});
