// MD energy-drop detection on constructed U(t) series whose events are
// known exactly: a loading ramp with drops, with noise below and above the
// threshold, and the noise estimate behind the relative threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "avalanche/md_events.hpp"

namespace granflow::avalanche {
namespace {

struct Drop {
  std::size_t start, length;  // samples: U falls from sample start to start + length
  double size, stress;
};

// U rises by `slope` per sample except during the drops, where it falls
// linearly by `size` (sigma likewise by `stress`); noise(i) is added to U.
template <class Noise>
EnergySeries sawtooth(std::size_t n, double slope, const std::vector<Drop>& drops, Noise noise) {
  EnergySeries s;
  double u = 10, sigma = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      bool in_drop = false;
      for (const Drop& d : drops)
        if (i > d.start && i <= d.start + d.length) {
          u -= d.size / static_cast<double>(d.length);
          sigma -= d.stress / static_cast<double>(d.length);
          in_drop = true;
        }
      if (!in_drop) {
        u += slope;
        sigma += 0.01 * slope;
      }
    }
    s.step.push_back(static_cast<std::int64_t>(100 * i));
    s.time.push_back(0.5 * static_cast<double>(i));
    s.strain.push_back(1e-3 * static_cast<double>(i));
    s.potential_energy.push_back(u + noise(i));
    s.shear_stress.push_back(sigma);
  }
  return s;
}

const std::vector<Drop> kDrops{{20, 1, 0.5, 0.02}, {50, 4, 2.0, 0.1}, {90, 2, 0.05, 0.004}};

TEST(MdEvents, CleanSawtoothGivesEveryDropExactly) {
  const auto s = sawtooth(120, 0.01, kDrops, [](std::size_t) { return 0.0; });
  const EventCatalogue e = detect_drops(s, DropThreshold{0.0, 0.0});
  ASSERT_EQ(e.size(), kDrops.size());
  for (std::size_t k = 0; k < kDrops.size(); ++k) {
    const Drop& d = kDrops[k];
    EXPECT_EQ(e.step[k], static_cast<std::int64_t>(100 * d.start));
    EXPECT_DOUBLE_EQ(e.strain[k], 1e-3 * static_cast<double>(d.start));
    EXPECT_NEAR(e.energy_drop[k], d.size, 1e-12);
    EXPECT_NEAR(e.stress_drop[k], d.stress, 1e-12);
    EXPECT_DOUBLE_EQ(e.duration[k], 0.5 * static_cast<double>(d.length));
    EXPECT_NEAR(e.strain_span[k], 1e-3 * static_cast<double>(d.length), 1e-15);
    EXPECT_EQ(e.moved_particles[k], -1);
    EXPECT_TRUE(std::isnan(e.participation_ratio[k]));
  }
  // An absolute threshold between the smallest and the next drop removes it.
  const EventCatalogue big = detect_drops(s, DropThreshold{0.1, 0.0});
  ASSERT_EQ(big.size(), 2u);
  EXPECT_NEAR(big.energy_drop[0], 0.5, 1e-12);
  EXPECT_NEAR(big.energy_drop[1], 2.0, 1e-12);
}

// Alternating noise of amplitude a > slope/2 turns every other increment
// negative: spurious one-sample drops of 2a - slope.
double alternating(std::size_t i, double a) { return i % 2 ? a : -a; }

TEST(MdEvents, NoiseBelowThresholdIsIgnored) {
  const double a = 0.02;  // spurious drops 0.03; real drops 0.5 and 2.0 remain
  const auto s = sawtooth(120, 0.01, {kDrops[0], kDrops[1]}, [a](std::size_t i) { return alternating(i, a); });
  const EventCatalogue e = detect_drops(s, DropThreshold{0.1, 0.0});
  ASSERT_EQ(e.size(), 2u);
  // A run may start one sample early, where the noise falls into the drop.
  EXPECT_NEAR(e.step[0], 100 * 20, 100);
  EXPECT_NEAR(e.step[1], 100 * 50, 100);
  // Each run's ends carry the noise: the size is known to within 2a.
  EXPECT_NEAR(e.energy_drop[0], 0.5, 2 * a + 1e-12);
  EXPECT_NEAR(e.energy_drop[1], 2.0, 2 * a + 1e-12);
}

TEST(MdEvents, NoiseAboveThresholdIsCounted) {
  const double a = 0.02;
  const auto s = sawtooth(120, 0.01, {kDrops[0], kDrops[1]}, [a](std::size_t i) { return alternating(i, a); });
  // With a threshold below the spurious drops (0.03) the noise becomes events.
  const EventCatalogue e = detect_drops(s, DropThreshold{0.01, 0.0});
  EXPECT_GT(e.size(), 40u);
  for (std::size_t k = 0; k < e.size(); ++k) EXPECT_GT(e.energy_drop[k], 0.01);
}

TEST(MdEvents, RelativeThresholdFollowsTheNoise) {
  // Gaussian noise of sd sigma on U: the median |dU| of increments
  // ~ N(slope, 2 sigma^2) is about 0.954 sigma for slope << sigma. A
  // decreasing run of noise falls by up to the noise's range, about 6 sigma
  // here, so 10 x the median (~9.5 sigma) keeps only the two real drops.
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 0.01);
  std::vector<double> noise(400);
  for (double& v : noise) v = g(rng);
  const std::vector<Drop> drops{{100, 1, 1.0, 0.05}, {250, 3, 0.6, 0.03}};
  const auto s = sawtooth(400, 0.001, drops, [&](std::size_t i) { return noise[i]; });
  const double med = step_noise(s.potential_energy);
  EXPECT_GT(med, 0.8 * 0.01);
  EXPECT_LT(med, 1.2 * 0.01);
  const EventCatalogue e = detect_drops(s, DropThreshold{0.0, 10.0});
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(e.energy_drop[0], 1.0, 0.1);
  EXPECT_NEAR(e.energy_drop[1], 0.6, 0.1);
  EXPECT_DOUBLE_EQ(applied_threshold(s, DropThreshold{0.0, 10.0}), 10 * med);
  EXPECT_DOUBLE_EQ(applied_threshold(s, DropThreshold{1.0, 10.0}), 1.0);
  // 3 x the median is below the noise's runs: spurious events get through.
  EXPECT_GT(detect_drops(s, DropThreshold{0.0, 3.0}).size(), 2u);
  // Without a threshold the noise itself produces many events.
  EXPECT_GT(detect_drops(s, DropThreshold{0.0, 0.0}).size(), 50u);
}

TEST(MdEvents, StepNoiseIsTheMedianAbsoluteIncrement) {
  EXPECT_DOUBLE_EQ(step_noise({0, 1, 3, 6}), 2.0);      // |dU| = 1, 2, 3
  EXPECT_DOUBLE_EQ(step_noise({0, 1, 3, 6, 10}), 2.5);  // 1, 2, 3, 4
  EXPECT_DOUBLE_EQ(step_noise({5}), 0.0);
}

TEST(MdEvents, SteadyNoiseIgnoresTheTransient) {
  // Loud increments before strain 0.12 (sample 120), the ramp step after.
  const auto s = sawtooth(200, 0.01, {}, [](std::size_t i) { return i < 120 ? alternating(i, 0.5) : 0.0; });
  EXPECT_GT(step_noise(s.potential_energy), 0.5);
  EXPECT_NEAR(steady_noise(s, 0.125), 0.01, 1e-12);
  EXPECT_EQ(steady_noise(s, 10.0), 0.0);  // no steady samples
}

// A drop of 1.0, a rise of 0.05, a drop of 0.8: one event of 1.75 once rises
// below 0.1 are merged, two without; a run after the rise that ends above
// the first's end is not joined; a rise above the merge level splits.
TEST(MdEvents, MergeJoinsDropsAcrossSmallRises) {
  EnergySeries s = sawtooth(60, 0.0, {{10, 2, 1.0, 0.1}}, [](std::size_t) { return 0.0; });
  std::vector<double>& u = s.potential_energy;
  for (std::size_t i = 13; i < u.size(); ++i) u[i] += 0.05;  // the rise at sample 13
  for (std::size_t i = 14; i < u.size(); ++i) u[i] -= 0.4 * static_cast<double>(std::min<std::size_t>(i - 13, 2));
  // u: 10 ... 10 (s10) 9.5 9.0 (s12) 9.05 (s13) 8.65 8.25 (s15) then flat
  const EventCatalogue apart = find_drops(s, 0.0, 0.0);
  ASSERT_EQ(apart.size(), 2u);
  EXPECT_NEAR(apart.energy_drop[0], 1.0, 1e-12);
  EXPECT_NEAR(apart.energy_drop[1], 0.8, 1e-12);
  const EventCatalogue merged = find_drops(s, 0.0, 0.1);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_NEAR(merged.energy_drop[0], 1.75, 1e-12);
  EXPECT_EQ(merged.step[0], 1000);
  EXPECT_DOUBLE_EQ(merged.duration[0], 0.5 * 5);   // samples 10 to 15
  EXPECT_EQ(find_drops(s, 0.0, 0.04).size(), 2u);  // the rise 0.05 is above 0.04
  // The cut applies to the merged size: 1.5 keeps the merged drop only.
  EXPECT_EQ(find_drops(s, 1.5, 0.1).size(), 1u);
  EXPECT_EQ(find_drops(s, 1.5, 0.0).size(), 0u);
  // A small second run that ends above the first's end is not joined.
  EnergySeries t = sawtooth(60, 0.0, {{10, 2, 1.0, 0.1}}, [](std::size_t) { return 0.0; });
  for (std::size_t i = 13; i < t.potential_energy.size(); ++i) t.potential_energy[i] += 0.08;
  for (std::size_t i = 14; i < t.potential_energy.size(); ++i) t.potential_energy[i] -= 0.02;
  const EventCatalogue kept = find_drops(t, 0.0, 0.1);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_NEAR(kept.energy_drop[0], 1.0, 1e-12);
}

TEST(MdEvents, RejectsBadSeries) {
  EnergySeries s = sawtooth(10, 0.01, {}, [](std::size_t) { return 0.0; });
  s.potential_energy[3] = std::nan("");
  EXPECT_THROW(detect_drops(s, {}), std::invalid_argument);
  s = sawtooth(10, 0.01, {}, [](std::size_t) { return 0.0; });
  s.time.pop_back();
  EXPECT_THROW(detect_drops(s, {}), std::invalid_argument);
  EXPECT_THROW(detect_drops(sawtooth(10, 0.01, {}, [](std::size_t) { return 0.0; }), DropThreshold{-1, 0}),
               std::invalid_argument);
  EXPECT_THROW(find_drops(sawtooth(10, 0.01, {}, [](std::size_t) { return 0.0; }), std::nan(""), 0),
               std::invalid_argument);
  EXPECT_THROW(find_drops(sawtooth(10, 0.01, {}, [](std::size_t) { return 0.0; }), 0, -1), std::invalid_argument);
}

}  // namespace
}  // namespace granflow::avalanche
