// Mean with a standard error from block averages (the samples of a sheared
// run are correlated, so the naive error would be too small).
#pragma once
#include <cmath>
#include <limits>
#include <vector>

namespace granflow {

struct MeanEstimate {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double stderr_ = std::numeric_limits<double>::quiet_NaN();
  std::size_t samples = 0;
};

// `blocks` contiguous blocks of equal length (the remainder at the start is
// dropped); the error is the spread of block means / sqrt(blocks). Fewer
// than 2 samples per block gives a NaN error.
inline MeanEstimate block_average(const std::vector<double>& x, std::size_t blocks = 10) {
  MeanEstimate e;
  e.samples = x.size();
  if (x.empty()) return e;
  double sum = 0;
  for (double v : x) sum += v;
  e.mean = sum / double(x.size());
  const std::size_t len = x.size() / blocks;
  if (len < 2) return e;
  const std::size_t skip = x.size() - len * blocks;
  std::vector<double> means(blocks, 0.0);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = 0; k < len; ++k) means[b] += x[skip + b * len + k];
    means[b] /= double(len);
  }
  double m = 0, var = 0;
  for (double v : means) m += v;
  m /= double(blocks);
  for (double v : means) var += (v - m) * (v - m);
  var /= double(blocks - 1);
  e.stderr_ = std::sqrt(var / double(blocks));
  return e;
}

}  // namespace granflow
