// Bootstrap over runs and events: per system size, draw the runs with
// replacement, then each drawn run's events with replacement, and refit.
// The percentile interval of the refits is the confidence interval.
#pragma once
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "avalanche/collapse.hpp"

namespace granflow::avalanche {

// Event sizes of one system size, one vector per run.
struct SizeRuns {
  double box_length = 0;
  std::vector<std::vector<double>> runs;
};

struct FitSettings {
  int bins_per_decade = 8;
  std::size_t min_count = 5;   // bins with fewer events are not fitted
  double fit_min_size = 0;     // bins centred below this size are not fitted
  CollapseBounds bounds;
};

// Densities of every size on common edges, restricted as the settings say.
std::vector<SizeCurve> fit_curves(const std::vector<SizeRuns>& sizes, const std::vector<double>& edges,
                                  const FitSettings& settings);

// Common log-bin edges over all events of all sizes (positive ones).
std::vector<double> common_edges(const std::vector<SizeRuns>& sizes, int bins_per_decade);

struct BootstrapResult {
  std::vector<double> tau, d_f;  // successful replicates
  int failures = 0;              // replicates with no overlap to fit
  double tau_low = 0, tau_high = 0, d_f_low = 0, d_f_high = 0;
};

// One resampled copy of the data.
std::vector<SizeRuns> resample(const std::vector<SizeRuns>& sizes, std::mt19937_64& rng);

// `replicates` refits on resampled data, each started from `start` (the fit
// of the full data; without it, from a grid); the interval holds
// `confidence` of them.
BootstrapResult bootstrap_collapse(const std::vector<SizeRuns>& sizes, const std::vector<double>& edges,
                                   const FitSettings& settings, int replicates, std::uint64_t seed,
                                   double confidence, std::optional<Start> start = std::nullopt);

// Linear-interpolated quantile q in [0, 1] of unsorted values.
double quantile(std::vector<double> values, double q);

}  // namespace granflow::avalanche
