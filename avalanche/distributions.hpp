// Size distributions of one system size: the complementary cumulative
// distribution (CCDF) and a log-binned probability density with Poisson
// errors, the input of the collapse fit.
#pragma once
#include <cstddef>
#include <vector>

namespace granflow::avalanche {

// C(x_k) = fraction of values >= x_k at each distinct value x_k, ascending.
struct Ccdf {
  std::vector<double> value, probability;
};
Ccdf ccdf(std::vector<double> values);

// Geometric bin edges from lo to hi (lo > 0), bins_per_decade per factor 10,
// the last edge >= hi.
std::vector<double> log_bin_edges(double lo, double hi, int bins_per_decade);

// Density of `values` in the bins: count / (n * width), error sqrt(count) /
// (n * width), at the bin's geometric centre; n counts every value, also
// those outside the edges. Bins with fewer than min_count values are left out.
struct Density {
  std::vector<double> size, density, error;
  std::vector<std::size_t> count;
};
Density log_binned_density(const std::vector<double>& values, const std::vector<double>& edges, std::size_t min_count);

}  // namespace granflow::avalanche
