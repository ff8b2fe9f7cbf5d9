// Velocity correlations (SCIENCE.md 5): C_pair(r) by pair counting with a
// cell list, C_field(r) as the isotropic inverse transform of the spectrum
// (Wiener-Khinchin), and the exponential fit of a tail for xi_S.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/fits.hpp"
#include "analysis/snapshot.hpp"

namespace granflow::analysis {

// Raw sums of one or more snapshots over bins [b dr, (b+1) dr), pairs
// counted once each (i < j, every periodic image within r_max).
struct PairSums {
  std::vector<double> dot_sum;      // sum of du_i . du_j
  std::vector<double> dot2_sum;     // sum of (du_i . du_j)^2, for the error
  std::vector<std::int64_t> count;  // pairs
  double u2_sum = 0;                // sum_i |du_i|^2
  std::int64_t particles = 0;

  void add(const PairSums& o);
};

template <int D>
PairSums pair_sums(const Snapshot<D>& s, double r_max, double dr);

// C_pair(r_b) = (dot_sum / count) / <|du|^2>, NaN for empty bins; and its
// standard error from the scatter of the pair products.
std::vector<double> pair_correlation(const PairSums& p);
std::vector<double> pair_correlation_stderr(const PairSums& p);

// C_field(r) = sum_m E(k_m) j(k_m r) / sum_m E(k_m), j = sin(x)/x in 3D and
// J_0(x) in 2D: the isotropic inverse transform of the shell spectrum E.
std::vector<double> field_correlation(int dimension, const std::vector<double>& k, const std::vector<double>& E,
                                      const std::vector<double>& r);

// xi from log C = a - r / xi over the bins with r in [r_min, r_max] up to
// the first bin where C is not positive. NaN (points < 3) if too short.
struct TailFit {
  double xi = 0, xi_stderr = 0;
  int points = 0;
};
TailFit fit_exponential_tail(const std::vector<double>& r, const std::vector<double>& c, double r_min, double r_max);

}  // namespace granflow::analysis
