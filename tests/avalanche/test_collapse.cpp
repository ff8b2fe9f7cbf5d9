// The FSSA collapse fit on synthetic catalogues of known tau and d_f: the
// point estimate and its bootstrap interval, the coverage of the intervals
// over repeated draws, and the quality measure itself.
#include <gtest/gtest.h>

#include <cmath>

#include "avalanche/bootstrap.hpp"
#include "avalanche/collapse.hpp"
#include "synthetic.hpp"

namespace granflow::avalanche {
namespace {

using testing::Truth;
const std::vector<double> kSizes{16, 24, 36, 54};

TEST(Collapse, FitRecoversTruthWithinInterval) {
  const Truth truth;
  const auto data = testing::draw_catalogues(kSizes, 4, 1000, truth, 7);
  FitSettings settings;
  const auto edges = common_edges(data, settings.bins_per_decade);
  const auto fit = fit_collapse(fit_curves(data, edges, settings), settings.bounds);
  ASSERT_TRUE(fit);
  const auto boot = bootstrap_collapse(data, edges, settings, 100, 11, 0.95, Start{fit->tau, fit->d_f});
  std::printf("tau %.4f [%.4f, %.4f]  d_f %.4f [%.4f, %.4f]  quality %.3f  used %zu evals %zu fail %d\n", fit->tau,
              boot.tau_low, boot.tau_high, fit->d_f, boot.d_f_low, boot.d_f_high, fit->quality, fit->points_used,
              fit->evaluations, boot.failures);
  EXPECT_EQ(boot.failures, 0);
  EXPECT_LE(boot.tau_low, truth.tau);
  EXPECT_GE(boot.tau_high, truth.tau);
  EXPECT_LE(boot.d_f_low, truth.d_f);
  EXPECT_GE(boot.d_f_high, truth.d_f);
  // The intervals must be informative, or covering the truth means nothing.
  EXPECT_LT(boot.tau_high - boot.tau_low, 0.2);
  EXPECT_LT(boot.d_f_high - boot.d_f_low, 0.6);
  // A good collapse scores about 1 (residuals of the size of the errors).
  EXPECT_LT(fit->quality, 2.0);
}

// Over repeated draws the 95% intervals must cover the truth at about their
// nominal rate. With 40 draws and true coverage 0.95 the count is 38 +- 1.4;
// we accept >= 33 (>= 82%, more than 3 sd below nominal), which still fails
// for intervals that are systematically too narrow or biased fits.
TEST(Collapse, IntervalsCoverTruthAtNominalRate) {
  const Truth truth;
  FitSettings settings;
  constexpr int kDraws = 40;
  int tau_covered = 0, d_f_covered = 0;
  double tau_width = 0, d_f_width = 0;
  for (int draw = 0; draw < kDraws; ++draw) {
    const auto data = testing::draw_catalogues(kSizes, 4, 600, truth, 1000 + draw);
    const auto edges = common_edges(data, settings.bins_per_decade);
    const auto fit = fit_collapse(fit_curves(data, edges, settings), settings.bounds);
    ASSERT_TRUE(fit) << "draw " << draw;
    const auto boot = bootstrap_collapse(data, edges, settings, 40, 5000 + draw, 0.95, Start{fit->tau, fit->d_f});
    ASSERT_EQ(boot.failures, 0) << "draw " << draw;
    tau_covered += boot.tau_low <= truth.tau && truth.tau <= boot.tau_high;
    d_f_covered += boot.d_f_low <= truth.d_f && truth.d_f <= boot.d_f_high;
    tau_width += (boot.tau_high - boot.tau_low) / kDraws;
    d_f_width += (boot.d_f_high - boot.d_f_low) / kDraws;
  }
  std::printf("coverage over %d draws: tau %d (mean width %.3f), d_f %d (mean width %.3f)\n", kDraws, tau_covered,
              tau_width, d_f_covered, d_f_width);
  EXPECT_GE(tau_covered, 33);
  EXPECT_GE(d_f_covered, 33);
  EXPECT_LT(tau_width, 0.25);
  EXPECT_LT(d_f_width, 0.8);
}

// The quality is about 1 at the truth and clearly worse away from it.
TEST(Collapse, QualityPrefersTruth) {
  const Truth truth;
  const auto data = testing::draw_catalogues(kSizes, 2, 2000, truth, 3);
  FitSettings settings;
  const auto curves = fit_curves(data, common_edges(data, settings.bins_per_decade), settings);
  const double at_truth = collapse_quality(curves, truth.tau, truth.d_f);
  EXPECT_LT(at_truth, 2.0);
  // Measured with this seed: 0.90 at the truth; 1.5-1.9 at d_f +- 0.4,
  // 3.4 at d_f +- 0.8; 1.1-1.2 at tau +- 0.05, 1.7-2.1 at tau +- 0.1.
  for (double dd : {-0.4, 0.4}) EXPECT_GT(collapse_quality(curves, truth.tau, truth.d_f + dd), 1.4 * at_truth);
  for (double dd : {-0.8, 0.8}) EXPECT_GT(collapse_quality(curves, truth.tau, truth.d_f + dd), 3 * at_truth);
  for (double dt : {-0.1, 0.1}) EXPECT_GT(collapse_quality(curves, truth.tau + dt, truth.d_f), 1.8 * at_truth);
}

// No overlap between the scaled curves: no collapse to judge.
TEST(Collapse, NoOverlapIsInfinite) {
  std::vector<SizeCurve> curves(2);
  curves[0].box_length = 10;
  curves[1].box_length = 100;
  for (int i = 0; i < 5; ++i) {
    curves[0].density.size.push_back(1 + i);
    curves[1].density.size.push_back(1 + i);
    for (auto* c : {&curves[0], &curves[1]}) {
      c->density.density.push_back(1.0 / (1 + i));
      c->density.error.push_back(0.1 / (1 + i));
      c->density.count.push_back(100);
    }
  }
  // d_f = 2 shifts the two curves apart by 2 ln 10 in X, more than their span.
  EXPECT_TRUE(std::isinf(collapse_quality(curves, 1.0, 2.0)));
  EXPECT_TRUE(std::isfinite(collapse_quality(curves, 1.0, 0.0)));
}

TEST(Collapse, OneSizeCannotBeFitted) {
  const auto data = testing::draw_catalogues({20}, 2, 500, Truth{}, 1);
  FitSettings settings;
  EXPECT_FALSE(fit_collapse(fit_curves(data, common_edges(data, 8), settings), settings.bounds));
}

}  // namespace
}  // namespace granflow::avalanche
