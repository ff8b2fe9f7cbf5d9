// fssa's units come from each run's own mean diameter d_m (issue 23,
// section 6): the same code-unit catalogues read as runs of another size
// ratio give lengths scaled by 1 / d_m, energies by 1 / d_m^2, stresses by
// d_m^(d-2) and the same exponents; runs of different d_m are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "avalanche/fssa.hpp"
#include "errors.hpp"
#include "md_series.hpp"

namespace granflow::avalanche {
namespace {

std::vector<RunEvents> runs_with_mean_diameter(double d_m) {
  testing::SeriesSpec spec;
  spec.truth = {1.3, 2.0};
  spec.samples = 8000;
  LoadOptions load;
  load.steady_strain = 0.2;
  auto runs = testing::md_like_runs({8, 12}, 2, spec, load, 5);
  for (RunEvents& r : runs) r.mean_diameter = d_m;
  return runs;
}

FssaOptions few_replicates() {
  FssaOptions o;
  o.bootstrap = 5;
  return o;
}

TEST(FssaUnits, ResultsScaleWithEachRunsMeanDiameter) {
  const double d_m = 1.5;  // size ratio 2: R_S = 0.5, R_L = 1.0
  const RouteResult base = analyse_route(runs_with_mean_diameter(testing::kTestMeanDiameter), few_replicates());
  const RouteResult other = analyse_route(runs_with_mean_diameter(d_m), few_replicates());
  const double ratio = testing::kTestMeanDiameter / d_m;
  EXPECT_DOUBLE_EQ(other.units.d_m, d_m);
  ASSERT_EQ(base.sizes.size(), other.sizes.size());
  for (std::size_t k = 0; k < base.sizes.size(); ++k) {
    EXPECT_NEAR(other.sizes[k].box_length_dm, base.sizes[k].box_length_dm * ratio, 1e-12);
    ASSERT_EQ(base.sizes[k].energy.value.size(), other.sizes[k].energy.value.size());
    for (std::size_t i = 0; i < base.sizes[k].energy.value.size(); ++i)
      EXPECT_NEAR(other.sizes[k].energy.value[i], base.sizes[k].energy.value[i] * ratio * ratio,
                  1e-12 * base.sizes[k].energy.value[i]);
    for (std::size_t i = 0; i < base.sizes[k].stress.value.size(); ++i)  // 3D: k_s / d_m
      EXPECT_NEAR(other.sizes[k].stress.value[i], base.sizes[k].stress.value[i] / ratio,
                  1e-12 * base.sizes[k].stress.value[i]);
  }
  EXPECT_NEAR(other.units.energy(other.drop_threshold), base.units.energy(base.drop_threshold) * ratio * ratio,
              1e-12 * base.units.energy(base.drop_threshold));
  ASSERT_TRUE(base.fit && other.fit);
  // A change of unit rescales every L^d_f by the same factor: the exponents stay.
  EXPECT_NEAR(other.fit->best.d_f, base.fit->best.d_f, 1e-3);
  EXPECT_NEAR(other.fit->best.tau, base.fit->best.tau, 1e-3);
}

TEST(FssaUnits, RunsOfDifferentMeanDiametersAreRefused) {
  auto runs = runs_with_mean_diameter(testing::kTestMeanDiameter);
  runs.back().mean_diameter = 1.5;
  try {
    split_by_route(runs);
    FAIL() << "mixed d_m accepted";
  } catch (const UsageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(runs.front().path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(runs.back().path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("1.5"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace granflow::avalanche
