// One MD drop threshold for every run of a collapse against per-run noise
// thresholds (docs/physics.md section 6, issue 23), on synthetic MD-like series
// (md_series.hpp): avalanches of known tau and d_f under white noise whose
// median |dU| grows like sqrt N = (L/8)^1.5, L = 8, 10, 13, 16 in 3D.
//
// The true d_f is 2.5, not the seed's 1.5, on purpose: per-run cuts grow
// like L^1.5, and a cut growing like L^d_f exactly leaves d_f alone and sends
// tau to 1 (each size's density normalised over S > c L^d_f is L^-d_f g(x)).
// With d_f != 1.5 the per-run cuts bias both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "avalanche/ccdf_collapse.hpp"
#include "avalanche/fssa.hpp"
#include "avalanche/size_samples.hpp"
#include "md_series.hpp"

namespace granflow::avalanche {
namespace {

const std::vector<double> kSizes{8, 10, 13, 16};

testing::SeriesSpec spec() {
  testing::SeriesSpec s;
  s.truth = {1.3, 2.5};
  s.samples = 40000;
  return s;
}

LoadOptions load() {
  LoadOptions l;
  l.steady_strain = 0.2;
  return l;
}

struct Fit {
  double tau, d_f;
};

// The joint fit on each run's drops above its own relative cut (8 medians).
Fit per_run_fit(const std::vector<RunEvents>& runs, const FitSettings& fit) {
  const auto own = with_events(size_samples(runs, own_threshold_events, 10));
  const auto f = fit_collapse(fit_curves(own, common_edges(own, fit.bins_per_decade), fit), fit.bounds);
  return f ? Fit{f->tau, f->d_f} : Fit{NAN, NAN};
}

TEST(FssaThreshold, CommonThresholdRecoversTruthWithinInterval) {
  const auto runs = testing::md_like_runs(kSizes, 6, spec(), load(), 3);
  FssaOptions o;
  o.bootstrap = 100;
  const RouteResult r = analyse_route(runs, o);
  ASSERT_TRUE(r.fit);
  const auto& b = r.fit->bootstrap;
  std::printf("common cut %.4g (%.3g x largest noise %.4g): tau %.3f [%.3f, %.3f]  d_f %.3f [%.3f, %.3f]  q %.3g\n",
              r.drop_threshold, r.threshold_multiple, r.largest_noise, r.fit->best.tau, b.tau_low, b.tau_high,
              r.fit->best.d_f, b.d_f_low, b.d_f_high, r.fit->best.quality);
  for (const ScanPoint& p : r.scan)
    std::printf("  scan %4g x: events %6zu tau %.3f d_f %.3f quality %.3g  d_f_ccdf %.3f  d_f_ccdf_own %.3f\n",
                p.multiple, p.events, p.tau, p.d_f, p.quality, p.d_f_ccdf, p.d_f_ccdf_own);
  ASSERT_TRUE(r.ccdf_fit);
  std::printf("seed's CCDF collapse, per-run cuts: d_f_ccdf %.3f [%.3f, %.3f]\n", r.ccdf_fit->best.d_f,
              r.ccdf_fit->bootstrap.d_f_low, r.ccdf_fit->bootstrap.d_f_high);
  EXPECT_LE(b.tau_low, 1.3);
  EXPECT_GE(b.tau_high, 1.3);
  EXPECT_LE(b.d_f_low, 2.5);
  EXPECT_GE(b.d_f_high, 2.5);
  EXPECT_LT(b.d_f_high - b.d_f_low, 0.8);  // an interval that says something
  EXPECT_LT(r.fit->best.quality, 2.0);
  // The scan holds every default multiple, cut at m x the largest noise.
  ASSERT_EQ(r.scan.size(), 5u);
  for (std::size_t k = 0; k < r.scan.size(); ++k)
    EXPECT_NEAR(r.scan[k].threshold, o.threshold.scan[k] * r.largest_noise, 1e-12);
  // The interval of the predicted exponent is d - 1 - d_f's, reversed.
  EXPECT_NEAR(r.predicted.low, 2 - b.d_f_high, 1e-12);
  EXPECT_NEAR(r.predicted.high, 2 - b.d_f_low, 1e-12);
}

// Why the default multiple is 4: below it the largest sizes' noise (runs of
// noise, and the noise's smear of the smallest avalanches) is in the
// catalogue and the collapse fails its errors.
TEST(FssaThreshold, DefaultMultipleIsPastTheNoise) {
  const auto runs = testing::md_like_runs(kSizes, 4, spec(), load(), 5);
  FssaOptions o;
  o.bootstrap = 1;
  o.threshold.scan = {1, 2, o.threshold.multiple};
  const RouteResult r = analyse_route(runs, o);
  ASSERT_EQ(r.scan.size(), 3u);
  std::printf("quality at 1, 2, %g x: %.3g %.3g %.3g\n", o.threshold.multiple, r.scan[0].quality, r.scan[1].quality,
              r.scan[2].quality);
  EXPECT_GT(r.scan[0].quality, 3.0);
  EXPECT_GT(r.scan[1].quality, 3.0);
  EXPECT_LT(r.scan[2].quality, 2.0);
}

// Over several draws, per-run thresholds bias the joint fit far more than
// the common one: tau towards 1 and d_f towards the noise's 1.5.
TEST(FssaThreshold, PerRunThresholdsBiasTheJointFit) {
  constexpr int kDraws = 6;
  double common_tau = 0, common_d_f = 0, own_tau = 0, own_d_f = 0;
  for (int k = 0; k < kDraws; ++k) {
    const auto runs = testing::md_like_runs(kSizes, 6, spec(), load(), 100 + k);
    FssaOptions o;
    o.bootstrap = 1;
    o.threshold.scan = {};
    const RouteResult r = analyse_route(runs, o);
    ASSERT_TRUE(r.fit);
    const Fit own = per_run_fit(r.runs, o.fit);
    std::printf("draw %d: common tau %.3f d_f %.3f   per-run tau %.3f d_f %.3f\n", k, r.fit->best.tau, r.fit->best.d_f,
                own.tau, own.d_f);
    common_tau += (r.fit->best.tau - 1.3) / kDraws;
    common_d_f += (r.fit->best.d_f - 2.5) / kDraws;
    own_tau += (own.tau - 1.3) / kDraws;
    own_d_f += (own.d_f - 2.5) / kDraws;
  }
  std::printf("mean bias: common tau %+.3f d_f %+.3f   per-run tau %+.3f d_f %+.3f\n", common_tau, common_d_f, own_tau,
              own_d_f);
  EXPECT_LT(std::abs(common_tau), 0.05);
  EXPECT_LT(std::abs(common_d_f), 0.15);
  EXPECT_LT(own_tau, -0.15);
  EXPECT_LT(own_d_f, -0.2);
  EXPECT_GT(std::abs(own_d_f), std::abs(common_d_f) + 0.15);
}

// The seed's estimator itself: catalogues S = L^a X with X of one law for
// every L collapse exactly at d_f = a, whatever the law; a cut that scales
// like L^a is invisible to it (it tracks how the lower cut scales).
TEST(FssaThreshold, CcdfCollapseRecoversTheScalingOfTheCatalogues) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double a : {1.2, 1.5, 2.2}) {
    std::vector<SizeRuns> sizes;
    for (double L : kSizes) {
      SizeRuns s;
      s.box_length = L;
      for (int run = 0; run < 3; ++run) {
        std::vector<double> v;
        for (int e = 0; e < 2000; ++e) v.push_back(std::pow(L, a) * std::pow(1 - u(rng), -1 / 0.4) * (1 + u(rng)));
        s.runs.push_back(std::move(v));
      }
      sizes.push_back(std::move(s));
    }
    const auto fit = fit_ccdf_collapse(sizes, CollapseBounds{}, 5);
    ASSERT_TRUE(fit);
    const auto boot = bootstrap_ccdf_collapse(sizes, CollapseBounds{}, 5, 50, 3, 0.95);
    std::printf("a %.2f: d_f_ccdf %.3f [%.3f, %.3f] distance %.3g\n", a, fit->d_f, boot.d_f_low, boot.d_f_high,
                fit->distance);
    EXPECT_NEAR(fit->d_f, a, 0.05);
    EXPECT_LE(boot.d_f_low, a);
    EXPECT_GE(boot.d_f_high, a);
    // Away from a the curves do not overlay.
    for (double off : {-0.5, 0.5}) {
      EXPECT_GT(ccdf_distance(sizes, a + off, 5), 3 * fit->distance);
      EXPECT_GT(ccdf_distance(sizes, a + off, 5), 2.0);
    }
  }
}

}  // namespace
}  // namespace granflow::avalanche
