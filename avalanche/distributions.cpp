#include "avalanche/distributions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granflow::avalanche {

Ccdf ccdf(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  Ccdf c;
  const double n = static_cast<double>(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0 && values[i] == values[i - 1]) continue;  // first of a tie holds all of it
    c.value.push_back(values[i]);
    c.probability.push_back(static_cast<double>(values.size() - i) / n);
  }
  return c;
}

std::vector<double> log_bin_edges(double lo, double hi, int bins_per_decade) {
  if (!(lo > 0) || !(hi >= lo) || bins_per_decade < 1)
    throw std::invalid_argument("log bins need 0 < lo <= hi and at least one bin per decade");
  const double ratio = std::pow(10.0, 1.0 / bins_per_decade);
  std::vector<double> edges{lo};
  // Grow by repeated powers of lo (not products) so the edges do not drift.
  for (int k = 1; edges.back() < hi || edges.size() < 2; ++k) edges.push_back(lo * std::pow(ratio, k));
  return edges;
}

Density log_binned_density(const std::vector<double>& values, const std::vector<double>& edges, std::size_t min_count) {
  std::vector<std::size_t> counts(edges.size() > 0 ? edges.size() - 1 : 0, 0);
  for (double v : values) {
    if (!(v >= edges.front()) || v > edges.back()) continue;
    auto it = std::upper_bound(edges.begin(), edges.end(), v);
    std::size_t bin = static_cast<std::size_t>(it - edges.begin()) - 1;
    if (bin >= counts.size()) bin = counts.size() - 1;  // v == last edge
    ++counts[bin];
  }
  Density d;
  const double n = static_cast<double>(values.size());
  for (std::size_t b = 0; b < counts.size(); ++b) {
    if (counts[b] < std::max<std::size_t>(min_count, 1)) continue;
    const double width = edges[b + 1] - edges[b];
    d.size.push_back(std::sqrt(edges[b] * edges[b + 1]));
    d.density.push_back(static_cast<double>(counts[b]) / (n * width));
    d.error.push_back(std::sqrt(static_cast<double>(counts[b])) / (n * width));
    d.count.push_back(counts[b]);
  }
  return d;
}

}  // namespace granflow::avalanche
