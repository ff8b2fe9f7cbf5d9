#include "analysis/pdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow::analysis {

Pdf make_pdf(const std::vector<double>& values, int bins) {
  Pdf p;
  p.count = std::int64_t(values.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (values.empty()) {
    p.mean = p.std = p.kurtosis = nan;
    return p;
  }
  double sum = 0;
  for (double x : values) sum += x;
  p.mean = sum / double(values.size());
  double m2 = 0, m4 = 0, spread = 0;
  for (double x : values) {
    const double d = x - p.mean, d2 = d * d;
    m2 += d2;
    m4 += d2 * d2;
    spread = std::max(spread, std::abs(d));
  }
  m2 /= double(values.size());
  m4 /= double(values.size());
  p.std = std::sqrt(m2);
  p.kurtosis = m2 > 0 ? m4 / (m2 * m2) : nan;
  if (!(spread > 0)) spread = 1;  // all equal: one bin holds them all
  const double width = 2 * spread / bins;
  std::vector<double> count(bins, 0.0);
  for (double x : values) count[std::clamp(int((x - p.mean + spread) / width), 0, bins - 1)] += 1;
  const double n = double(values.size());
  const double sd = p.std > 0 ? p.std : 1;
  for (int b = 0; b < bins; ++b) {
    const double x = p.mean - spread + (b + 0.5) * width;
    p.centre.push_back(x);
    p.density.push_back(count[b] / (n * width));
    p.gaussian.push_back(std::exp(-0.5 * std::pow((x - p.mean) / sd, 2)) / (sd * std::sqrt(2 * M_PI)));
    const double z = (x - p.mean) / sd;
    p.scaled_centre.push_back(z);
    p.scaled_density.push_back(count[b] / (n * width / sd));
    p.scaled_gaussian.push_back(std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI));
  }
  return p;
}

}  // namespace granflow::analysis
