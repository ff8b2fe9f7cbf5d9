// What distinguishes the methods along the way: gradient flow follows the
// steepest-descent path, FIRE keeps its steps within the cap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

#include "minimiser.hpp"
#include "probe.hpp"
#include "fixtures/packing.hpp"
#include "fixtures/quadratic_bowl.hpp"

using namespace granflow::minimisation;

// On U = sum lambda_k (x_k - c_k)^2 / 2 the flow dx/dt = F is
// x_k(t) - c_k = (x_k(0) - c_k) exp(-lambda_k t). Stopped part way (an
// iteration budget), the state must lie on that curve: t from the softest
// coordinate, then the largest relative deviation of the others. The local
// error is held at path_tolerance (1e-3) of the force per step and the
// deviation measured is ~2e-5; 1e-3 is allowed. FIRE, stopped the same way,
// is off by ~8e-3: it is not the steepest-descent path.
namespace {

double deviation_from_flow(const std::string_view minimiser) {
  const std::vector<double> lambda{1, 2, 3, 5, 8, 13};
  const std::vector<double> centre{0.1, -0.2, 0.3, -0.4, 0.5, -0.6};
  landscape::QuadraticBowl bowl(1, lambda, centre);
  std::vector<double> x(6, 1.0);
  MinimiserSettings s;
  s.gradient_flow.stiffness = 13;
  s.max_iterations = 40;
  const MinimiserResult r = make_minimiser(minimiser)->minimise(bowl, x, s);
  EXPECT_EQ(r.status, Status::max_iterations);
  const double t = -std::log((x[0] - centre[0]) / (1.0 - centre[0]));
  EXPECT_GT(t, 0.5) << "the descent should be well under way";
  double worst = 0;
  for (std::size_t k = 1; k < x.size(); ++k) {
    const double expected = (1.0 - centre[k]) * std::exp(-lambda[k] * t);
    worst = std::max(worst, std::abs(x[k] - centre[k] - expected) / std::abs(1.0 - centre[k]));
  }
  return worst;
}

}  // namespace

TEST(GradientFlowPath, FollowsTheAnalyticSolutionOnABowl) {
  EXPECT_LE(deviation_from_flow("gradient-flow"), 1e-3);
  EXPECT_GT(deviation_from_flow("fire"), 1e-3);
}

// Every FIRE step moves no particle further than min(max_step, the
// objective's max_step_hint), even from a heavily overlapping start.
TEST(FireSteps, RespectTheDisplacementCap) {
  auto p = landscape::random_packing(2, 32, 0.95, 7);
  p.objective.set_max_step_hint(0.02);
  struct Steps final : Objective {
    explicit Steps(Objective& o) : inner(o) {}
    Objective& inner;
    std::vector<double> last;
    double largest = 0;
    std::size_t particles() const override { return inner.particles(); }
    int dimension() const override { return inner.dimension(); }
    double max_step_hint() const override { return inner.max_step_hint(); }
    double evaluate(std::span<const double> x, std::span<double> f) override {
      const int d = dimension();
      if (!last.empty())
        for (std::size_t i = 0; i < x.size(); i += d) {
          double m2 = 0;
          for (int a = 0; a < d; ++a) m2 += (x[i + a] - last[i + a]) * (x[i + a] - last[i + a]);
          largest = std::max(largest, std::sqrt(m2));
        }
      last.assign(x.begin(), x.end());
      return inner.evaluate(x, f);
    }
  } steps(p.objective);
  MinimiserSettings s;
  const MinimiserResult r = make_minimiser("fire")->minimise(steps, p.x, s);
  ASSERT_EQ(r.status, Status::converged);
  EXPECT_GT(steps.largest, 0.01);  // the cap was reached, not avoided
  // A half step back (dt v / 2) may add to the next step's displacement.
  EXPECT_LE(steps.largest, 1.5 * 0.02 * (1 + 1e-12));
}
