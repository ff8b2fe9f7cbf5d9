// The reference study's collapse (docs/physics.md section 6): d_f alone, the
// shift in ln(Delta E / L^d_f) that best overlays each size's CCDF, each
// normalised over its own events. Beside the joint (tau, d_f) fit, never
// alone: with a lower cut that moves with L (per-run noise thresholds grow
// like sqrt N) it measures how the cut scales as much as the avalanches.
//
// The distance at d_f: for every pair of sizes, ln P(>= x) of both curves
// (linear in x = ln Delta E - d_f ln L between their points, down to
// min_count events above) compared at 32 points across their overlap,
// each squared difference over the Poisson variances 1/(n P) of the two;
// pairs weighted by the overlap's share of the narrower curve. Infinite
// when the overlaps add up to less than half the pairs (the curves apart).
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "avalanche/bootstrap.hpp"
#include "avalanche/collapse.hpp"

namespace granflow::avalanche {

double ccdf_distance(const std::vector<SizeRuns>& sizes, double d_f, std::size_t min_count);

struct CcdfFit {
  double d_f = 0, distance = 0;
};

// The best of `grid` d_f values over the bounds, refined by golden section
// within one grid step. Empty for fewer than two sizes with events or no
// overlap anywhere.
std::optional<CcdfFit> fit_ccdf_collapse(const std::vector<SizeRuns>& sizes, const CollapseBounds& bounds,
                                         std::size_t min_count, int grid = 40);

struct CcdfBootstrap {
  std::vector<double> d_f;  // successful replicates
  int failures = 0;
  double d_f_low = 0, d_f_high = 0;
};

// Refits on resampled data (bootstrap.hpp's runs and blocks), each from a
// coarse 20-point grid.
CcdfBootstrap bootstrap_ccdf_collapse(const std::vector<SizeRuns>& sizes, const CollapseBounds& bounds,
                                      std::size_t min_count, int replicates, std::uint64_t seed, double confidence);

}  // namespace granflow::avalanche
