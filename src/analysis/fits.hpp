// Small fits shared by the pipeline: straight lines by least squares
// (Eigen) and the maximum-likelihood fit of a discrete power law with an
// exponential cut-off (NLopt, errors from the observed information, Eigen).
#pragma once
#include <cstdint>
#include <vector>

namespace granflow::analysis {

struct LineFit {
  double slope = 0, intercept = 0;
  double slope_stderr = 0;  // from the residuals (NaN with 2 points)
  int points = 0;
};

// y = intercept + slope x by ordinary least squares; needs >= 2 points.
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

struct CutoffPowerLawFit {
  double alpha = 0, nu = 0;
  double alpha_stderr = 0, nu_stderr = 0;
  double log_likelihood = 0;
  std::int64_t samples = 0;
  bool converged = false;
};

// P(N) = N^-alpha exp(-N / nu) / Z on the integers n_min..n_max, fitted
// by maximum likelihood to the histogram count[N] (count.size() > n_max).
CutoffPowerLawFit fit_cutoff_power_law(const std::vector<std::int64_t>& count, std::int64_t n_min, std::int64_t n_max);

}  // namespace granflow::analysis
