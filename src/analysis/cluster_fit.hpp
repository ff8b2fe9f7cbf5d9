// The fit of P(N_C) ~ N_C^-alpha exp(-N_C / nu) above a lower cut N_min
// chosen by the Kolmogorov-Smirnov distance between the data above the
// cut and the fitted model (Clauset, Shalizi and Newman 2009), with errors
// from a bootstrap over snapshots.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "analysis/fits.hpp"

namespace granflow::analysis {

// One snapshot's clusters: (size, number of clusters of that size).
using SizeCounts = std::vector<std::pair<std::int64_t, std::int64_t>>;

struct ClusterFit {
  CutoffPowerLawFit fit;
  std::int64_t n_min = 1;
  double ks_distance = 0;
  bool n_min_chosen = false;  // by the KS distance (else given)
  int bootstrap_replicates = 0;
  double alpha_bootstrap_stderr = 0, nu_bootstrap_stderr = 0;
};

// max |F_data - F_model| over n_min..n_max of the sizes at or above n_min.
double ks_distance(const std::vector<std::int64_t>& count, const CutoffPowerLawFit& fit, std::int64_t n_min,
                   std::int64_t n_max);

// count[s] clusters of size s (0..n_max); n_min > 0 fixes the cut, 0 chooses it.
ClusterFit fit_cluster_sizes(const std::vector<std::int64_t>& count, std::int64_t n_max, std::int64_t n_min,
                             const std::vector<SizeCounts>& snapshots, int replicates);

}  // namespace granflow::analysis
