// Exponents of E(k) ~ k^beta from shell sums (docs/physics.md 5). The primary
// estimator fits the shell-averaged power law
//   ln e_m = ln A + ln mean_{k in shell m} |k|^(beta - (d-1)),
// exact for a power law at any number of shells and any offset (a shell's
// wavevectors are kept as a fine histogram of |k|). Beside it, named, the
// straight-line fits of ln E at each shell's mean |k| and at shell centres
// (the seed's likely convention, biased upward by the lopsided low shells).
// Errors by a block jackknife over consecutive snapshots.
#pragma once
#include <string>
#include <vector>

#include "analysis/spectrum.hpp"

namespace granflow::analysis {

enum class SpectrumEstimator { shell_average, shell_mean_k, shell_centre };

// The pooled sums of some snapshots: per shell e, its count and |k| histogram.
struct PooledShells {
  int dimension = 3;
  double dk = 0;
  std::vector<double> e_sum, count, k_sum;
  std::vector<double> bin_count, bin_q_sum;  // [shell * kShellBins + bin], q = |k| / dk

  explicit PooledShells(int d = 3, double dk_ = 0, int shells = 0);
  void add(const ShellSums& row, double sign = 1);  // sign -1 removes a row
  int shells() const { return int(e_sum.size()); }
  double e(int m) const { return e_sum[m] / count[m]; }
  double mean_k(int m) const { return dk * k_sum[m] / count[m]; }
  // mean over the shell's wavevectors of |k|^p
  double mean_k_power(int m, double p) const;
};

struct ExponentFit {
  double beta = 0, standard_error = 0;
  int shells = 0;
};

// The exponent over shells [first, last] (0-based, inclusive) of pooled
// sums; weights (shell_average only) are 1 / var(ln e_m).
double spectrum_exponent(const PooledShells& p, SpectrumEstimator how, int first, int last,
                         const std::vector<double>& weights);

// Per-shell weights 1 / var(ln e_m) from the scatter of the snapshots'
// shell means (the shell's count for fewer than two snapshots).
std::vector<double> shell_weights(const std::vector<ShellSums>& rows, const PooledShells& pooled);

// Estimate and block-jackknife standard error (blocks of consecutive rows,
// at most max_blocks; NaN error for one row).
ExponentFit jackknife_exponent(const std::vector<ShellSums>& rows, int dimension, double dk, SpectrumEstimator how,
                               int first, int last, int max_blocks = 10);

std::string estimator_name(SpectrumEstimator how);

}  // namespace granflow::analysis
