// The shared force test, the settings checks and the factory.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "convergence.hpp"
#include "minimiser.hpp"
#include "fixtures/quadratic_bowl.hpp"

using namespace granflow::minimisation;

TEST(ForceNorms, PerParticleMaxAndTwoNorm) {
  // Particles (3, 4) and (0, 1) in 2D: |F_0| = 5, |F_1| = 1, |F|_2 = sqrt(26).
  const std::vector<double> f{3, 4, 0, 1};
  const ForceNorms n = force_norms(f, 2);
  EXPECT_EQ(n.max_particle, 5.0);
  EXPECT_DOUBLE_EQ(n.two_norm, std::sqrt(26.0));
  EXPECT_TRUE(n.finite);
  // The same numbers read as 1D particles: the max is a single entry.
  EXPECT_EQ(force_norms(f, 1).max_particle, 4.0);
}

TEST(ForceNorms, NonFiniteEntriesAreFlagged) {
  std::vector<double> f(10000, 1e-3);
  f[7777] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(force_norms(f, 2).finite);
  f[7777] = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(force_norms(f, 2).finite);
  f[7777] = 1e-3;
  EXPECT_TRUE(force_norms(f, 2).finite);
}

TEST(Criterion, AbsoluteRelativeAndTwoNorm) {
  const std::vector<double> f{3e-12, 4e-12, 0, 1e-12};
  const ForceNorms n = force_norms(f, 2);
  ConvergenceCriterion c;  // max_i |F_i| <= 1e-11
  EXPECT_TRUE(c.converged(n, std::nullopt));
  c.tolerance = 4e-12;
  EXPECT_FALSE(c.converged(n, std::nullopt));
  c.measure = ForceMeasure::two_norm;
  c.tolerance = 5.2e-12;  // sqrt(26) e-12 = 5.099e-12
  EXPECT_TRUE(c.converged(n, std::nullopt));
  EXPECT_DOUBLE_EQ(c.residual(n), std::sqrt(26.0) * 1e-12);

  ConvergenceCriterion r;
  r.kind = ToleranceKind::relative;
  r.tolerance = 1e-9;
  EXPECT_TRUE(r.converged(n, 0.01));    // 5e-12 <= 1e-11
  EXPECT_FALSE(r.converged(n, 0.001));  // 5e-12 >  1e-12
  EXPECT_THROW(r.converged(n, std::nullopt), std::invalid_argument);
  // No contacts: zero force and zero scale count as converged.
  EXPECT_TRUE(r.converged(force_norms(std::vector<double>(4, 0.0), 2), 0.0));
}

TEST(Settings, BadValuesNameTheKey) {
  auto message = [](MinimiserSettings s) {
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  MinimiserSettings s;
  EXPECT_EQ(message(s), "accepted");
  s.convergence.tolerance = 0;
  EXPECT_NE(message(s).find("force tolerance"), std::string::npos);
  s = {};
  s.fire.dt_max = 0.01;  // below dt_start
  EXPECT_NE(message(s).find("fire.dt_max"), std::string::npos);
  s = {};
  s.max_iterations = 0;
  EXPECT_NE(message(s).find("max_iterations"), std::string::npos);
  s = {};
  s.gradient_flow.stiffness = -1;
  EXPECT_NE(message(s).find("gradient_flow.stiffness"), std::string::npos);
}

TEST(Factory, MakesEachNamedMinimiser) {
  for (auto name : kMinimiserNames) EXPECT_EQ(make_minimiser(name)->name(), name);
}

TEST(Factory, UnknownNameListsTheChoices) {
  try {
    make_minimiser("conjugate-gradient");
    FAIL() << "an unknown name was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("\"conjugate-gradient\""), std::string::npos) << m;
    for (auto name : kMinimiserNames) EXPECT_NE(m.find("\"" + std::string(name) + "\""), std::string::npos) << m;
  }
}

TEST(Factory, SizeMismatchAndRelativeTestWithoutScaleAreErrors) {
  auto bowl = landscape::QuadraticBowl::with_condition_number(6, 2, 10);
  std::vector<double> x(5, 0.0);
  MinimiserSettings s;
  for (auto name : kMinimiserNames) EXPECT_THROW(make_minimiser(name)->minimise(bowl, x, s), std::invalid_argument);
  x.assign(6, 0.0);
  s.convergence.kind = ToleranceKind::relative;
  for (auto name : kMinimiserNames) EXPECT_THROW(make_minimiser(name)->minimise(bowl, x, s), std::invalid_argument);
}
