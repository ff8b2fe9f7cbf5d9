// How the MD results depend on the drop threshold: at each multiple m of the
// largest steady noise, both estimators on the drops above the common cut
// m x largest noise (the joint fit's tau, d_f and collapse quality, the
// seed's d_f_ccdf), and the seed's estimator with per-run cuts m x each
// run's own noise (as the reference study cuts). Point fits only (no
// bootstrap), so the scan stays cheap. With merging on, the scan is done for
// the unmerged drops too.
#pragma once
#include <cstddef>
#include <vector>

#include "avalanche/bootstrap.hpp"
#include "avalanche/run_events.hpp"

namespace granflow::avalanche {

struct ScanPoint {
  double multiple = 0;                     // of the largest steady noise
  double threshold = 0;                    // the common cut [k_s (2R_S)^2]
  double merge_rise = 0;                   // in each run's noise; 0: drops not merged
  std::size_t events = 0, own_events = 0;  // above the common cut / the per-run cuts
  double tau, d_f, quality;                // joint fit at the common cut (NaN without a fit)
  double d_f_ccdf;                         // the seed's estimator at the common cut
  double d_f_ccdf_own;                     // the seed's estimator at the per-run cuts
};

// `runs` sorted by L, one route; empty without MD runs or noise.
std::vector<ScanPoint> threshold_scan(const std::vector<RunEvents>& runs, const std::vector<double>& multiples,
                                      double merge_rise, const FitSettings& fit);

}  // namespace granflow::avalanche
