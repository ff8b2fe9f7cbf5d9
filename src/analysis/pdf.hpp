// Probability densities of one component (raw and scaled by its standard
// deviation) with the Gaussian of the same mean and variance, and the
// kurtosis <(x - mu)^4> / <(x - mu)^2>^2 (3 for a Gaussian).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace granflow::analysis {

// Raw power sums n, sum x, sum x^2, sum x^3, sum x^4 of a set of values:
// they add across snapshots and runs.
struct PowerSums {
  std::array<double, 5> s{};
  void add(double x) {
    double p = 1;
    for (double& v : s) {
      v += p;
      p *= x;
    }
  }
  void add(const PowerSums& o) {
    for (int i = 0; i < 5; ++i) s[i] += o.s[i];
  }
};

struct Pdf {
  std::vector<double> centre, density, gaussian;                       // raw values
  std::vector<double> scaled_centre, scaled_density, scaled_gaussian;  // x / std
  double mean = 0, std = 0, kurtosis = 0;
  std::int64_t count = 0;
};

// Histogram of `bins` equal bins over [-max|x - mean|, +max|x - mean|]
// around the mean; moments by two passes (exact for the pooled values).
Pdf make_pdf(const std::vector<double>& values, int bins);

}  // namespace granflow::analysis
