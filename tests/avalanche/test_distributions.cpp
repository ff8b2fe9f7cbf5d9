// CCDF and log-binned density on hand-computed cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "avalanche/bootstrap.hpp"
#include "avalanche/distributions.hpp"

namespace granflow::avalanche {
namespace {

TEST(Distributions, CcdfHandCase) {
  const Ccdf c = ccdf({3, 1, 2, 2, 5});
  ASSERT_EQ(c.value, (std::vector<double>{1, 2, 3, 5}));
  // P(S >= 1) = 5/5, P(S >= 2) = 4/5, P(S >= 3) = 2/5, P(S >= 5) = 1/5.
  ASSERT_EQ(c.probability.size(), 4u);
  EXPECT_DOUBLE_EQ(c.probability[0], 1.0);
  EXPECT_DOUBLE_EQ(c.probability[1], 0.8);
  EXPECT_DOUBLE_EQ(c.probability[2], 0.4);
  EXPECT_DOUBLE_EQ(c.probability[3], 0.2);
  EXPECT_TRUE(ccdf({}).value.empty());
}

TEST(Distributions, LogEdgesCoverTheRange) {
  const auto e = log_bin_edges(1.0, 100.0, 2);
  ASSERT_EQ(e.size(), 5u);  // 1, 3.16, 10, 31.6, 100
  EXPECT_DOUBLE_EQ(e[0], 1.0);
  EXPECT_NEAR(e[2], 10.0, 1e-12);
  EXPECT_NEAR(e[4], 100.0, 1e-12);
  EXPECT_GE(log_bin_edges(2.0, 2.0, 4).size(), 2u);
  EXPECT_THROW(log_bin_edges(0.0, 1.0, 4), std::invalid_argument);
}

TEST(Distributions, DensityHandCase) {
  // Edges 1, 10, 100 (one bin per decade); values 2, 5 in the first bin, 50
  // in the second, 0.5 outside; n = 4 counts the outside value too.
  const Density d = log_binned_density({2, 5, 50, 0.5}, {1, 10, 100}, 1);
  ASSERT_EQ(d.size.size(), 2u);
  EXPECT_NEAR(d.size[0], std::sqrt(10.0), 1e-12);
  EXPECT_DOUBLE_EQ(d.density[0], 2.0 / (4 * 9));
  EXPECT_DOUBLE_EQ(d.error[0], std::sqrt(2.0) / (4 * 9));
  EXPECT_DOUBLE_EQ(d.density[1], 1.0 / (4 * 90));
  EXPECT_EQ(d.count[1], 1u);
  // min_count 2 drops the second bin.
  EXPECT_EQ(log_binned_density({2, 5, 50, 0.5}, {1, 10, 100}, 2).size.size(), 1u);
}

TEST(Distributions, QuantileInterpolates) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

// Resampling keeps the number of runs and each drawn run's event count,
// and draws only events of that size's runs.
TEST(Distributions, ResampleRunsThenEvents) {
  std::vector<SizeRuns> sizes{{10, {{1, 2, 3}, {10, 20}}, {}, {}}, {20, {{100}}, {}, {}}};
  std::mt19937_64 rng(1);
  for (int rep = 0; rep < 20; ++rep) {
    const auto r = resample(sizes, rng);
    ASSERT_EQ(r.size(), 2u);
    ASSERT_EQ(r[0].runs.size(), 2u);
    for (const auto& run : r[0].runs) {
      ASSERT_TRUE(run.size() == 3 || run.size() == 2);
      for (double v : run) EXPECT_TRUE(run.size() == 3 ? v < 5 : v >= 10);
    }
    EXPECT_EQ(r[1].runs, (std::vector<std::vector<double>>{{100}}));
  }
}

// With strain blocks a drawn run is made of whole blocks: every block drawn
// comes with all of its events, and the run keeps its number of blocks.
TEST(Distributions, ResampleBlocksKeepsConsecutiveEventsTogether) {
  SizeRuns s;
  s.box_length = 10;
  s.runs = {{1, 2, 3, 10, 20, 100}};
  s.block = {strain_blocks({1.05, 1.1, 1.2, 1.5, 1.6, 1.95}, 1.0, 2.0, 3)};
  s.blocks = {3};
  EXPECT_EQ(s.block[0], (std::vector<std::size_t>{0, 0, 0, 1, 1, 2}));
  std::mt19937_64 rng(3);
  bool varied = false;
  for (int rep = 0; rep < 50; ++rep) {
    const auto r = resample({s}, rng);
    ASSERT_EQ(r[0].runs.size(), 1u);
    std::vector<double> v = r[0].runs[0];
    const auto n = [&](double x) { return std::count(v.begin(), v.end(), x); };
    EXPECT_EQ(n(1), n(2));
    EXPECT_EQ(n(2), n(3));
    EXPECT_EQ(n(10), n(20));
    EXPECT_EQ(n(1) + n(10) + n(100), 3);  // three blocks drawn
    varied = varied || v.size() != 6;
  }
  EXPECT_TRUE(varied);
  // Strains outside the window fall into the end blocks.
  EXPECT_EQ(strain_blocks({0.5, 2.5}, 1.0, 2.0, 4), (std::vector<std::size_t>{0, 3}));
}

}  // namespace
}  // namespace granflow::avalanche
