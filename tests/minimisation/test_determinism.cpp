// Same input, same output, bit for bit: twice in a row, and with 1 and 2
// OpenMP threads (the reductions over N d entries are blocked, reduce.hpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <string>
#include <vector>

#include "minimiser.hpp"
#include "reduce.hpp"
#include "fixtures/packing.hpp"
#include "fixtures/quadratic_bowl.hpp"

using namespace granflow::minimisation;

namespace {

class Determinism : public ::testing::TestWithParam<std::string_view> {};

struct Outcome {
  std::vector<double> x;
  MinimiserResult r;
};

Outcome run(std::string_view name, Objective& o, std::vector<double> x, const MinimiserSettings& s) {
  Outcome out;
  out.r = make_minimiser(name)->minimise(o, x, s);
  out.x = std::move(x);
  return out;
}

void expect_identical(const Outcome& a, const Outcome& b) {
  EXPECT_EQ(a.r.status, Status::converged);
  EXPECT_EQ(a.r.status, b.r.status);
  EXPECT_EQ(a.r.iterations, b.r.iterations);
  EXPECT_EQ(a.r.force_evaluations, b.r.force_evaluations);
  EXPECT_EQ(a.r.energy, b.r.energy);
  EXPECT_EQ(a.r.residual, b.r.residual);
  EXPECT_EQ(a.x, b.x);  // bitwise: operator== on doubles
}

}  // namespace

TEST_P(Determinism, RepeatedRunOnAPacking) {
  auto p = landscape::random_packing(3, 32, 0.72, 9);
  MinimiserSettings s;
  const Outcome a = run(GetParam(), p.objective, p.x, s);
  const Outcome b = run(GetParam(), p.objective, p.x, s);
  expect_identical(a, b);
}

TEST_P(Determinism, OneAndTwoThreads) {
  // More than kParallelBlocks summation blocks, so the parallel paths run;
  // a mild condition number keeps the flow short.
  const std::size_t n = detail::kParallelBlocks * detail::kBlock + 1000;
  auto bowl = landscape::QuadraticBowl::with_condition_number(n, 2, 4);
  MinimiserSettings s;
  s.gradient_flow.stiffness = 4;
  const std::vector<double> start(n, 0.5);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Outcome one = run(GetParam(), bowl, start, s);
  omp_set_num_threads(2);
  const Outcome two = run(GetParam(), bowl, start, s);
  omp_set_num_threads(threads);
  expect_identical(one, two);
}

INSTANTIATE_TEST_SUITE_P(AllMinimisers, Determinism, ::testing::ValuesIn(kMinimiserNames), [](const auto& info) {
  std::string s(info.param);
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
});
