// Bootstrap over runs and blocks of strain: per system size, draw the runs
// with replacement, then each drawn run's blocks of consecutive strain with
// replacement (events close in strain are correlated: an avalanche triggers
// the next), and refit. Without blocks every event is its own block. The
// percentile interval of the refits is the confidence interval.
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
  // Per run: the strain block of each event and the run's number of blocks
  // (empty: each event its own block).
  std::vector<std::vector<std::size_t>> block;
  std::vector<std::size_t> blocks;
};

// The block of each strain when [start, end] is cut into `count` blocks of
// equal strain (values outside go to the end blocks).
std::vector<std::size_t> strain_blocks(const std::vector<double>& strain, double start, double end, std::size_t count);

struct FitSettings {
  int bins_per_decade = 8;
  std::size_t min_count = 5;  // bins with fewer events are not fitted
  double fit_min_size = 0;    // bins centred below this size are not fitted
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

// `replicates` refits on resampled data, each from the best of a coarse
// 7 x 7 grid and `start` (the fit of the full data), so a replicate can
// leave the full fit's basin; the interval holds `confidence` of them.
BootstrapResult bootstrap_collapse(const std::vector<SizeRuns>& sizes, const std::vector<double>& edges,
                                   const FitSettings& settings, int replicates, std::uint64_t seed, double confidence,
                                   std::optional<Start> start = std::nullopt);

// Linear-interpolated quantile q in [0, 1] of unsorted values.
double quantile(std::vector<double> values, double q);

}  // namespace granflow::avalanche
