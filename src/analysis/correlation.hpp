// Velocity correlations (docs/physics.md 5): the seed's density-weighted C(r) and
// C_pair(r) by pair counting with a cell list, C_field(r) as the isotropic
// inverse transform of the spectrum (Wiener-Khinchin), and the exponential
// fits of a tail for xi_S.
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

// The seed's C(r) = sum_(i!=j) du_i . du_j delta(r - r_ij) / (N rho V_b <|du|^2>),
// V_b the volume of bin b's shell: the density-weighted distinct-pair
// correlation (it carries g(r)); and its standard error from the scatter
// of the pair products.
std::vector<double> density_weighted_correlation(const PairSums& p, int dimension, double rho, double dr);
std::vector<double> density_weighted_correlation_stderr(const PairSums& p, int dimension, double rho, double dr);

// What C_field needs of the pooled spectrum: per shell its mean |k|, mean
// |du_hat|^2 and wavevectors per snapshot; N, the volume and <|du|^2>.
struct ShellPower {
  std::vector<double> k, mode_power, modes;
  double particles = 0, volume = 0, mean_u2 = 0;
};

// C_field(r) = sum_m n_m (P_m - N <|du|^2>) j(k_m r) / (V N rho <|du|^2>),
// j = sin(x)/x in 3D and J_0(x) in 2D: the isotropic inverse transform of
// the spectrum without the self term N <|du|^2> (which would ring at the
// k cut), in the normalisation of the density-weighted C(r).
std::vector<double> field_correlation(int dimension, const ShellPower& s, const std::vector<double>& r);

// xi from log C = a - r / xi over the bins with r in [r_min, r_max] up to
// the first bin where C is not positive. NaN (points < 3) if too short.
struct TailFit {
  double xi = 0, xi_stderr = 0;
  int points = 0;
  double r_min = 0, r_max = 0;  // the window fitted
};
TailFit fit_exponential_tail(const std::vector<double>& r, const std::vector<double>& c, double r_min, double r_max);

// The same fit weighted by the bin errors (weights (C / dC)^2 on log C),
// from r_min up to the last bin before C first falls below 2 standard errors.
TailFit fit_weighted_exponential_tail(const std::vector<double>& r, const std::vector<double>& c,
                                      const std::vector<double>& c_stderr, double r_min, double r_max);

}  // namespace granflow::analysis
