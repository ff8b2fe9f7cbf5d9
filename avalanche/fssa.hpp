// The fssa analysis of many runs: group by route and system size L, the
// CCDFs of Delta E and Delta sigma per L, the joint (tau, d_f) collapse fit
// over one common MD drop threshold (drop_thresholds.hpp) and beside it the
// reference study's CCDF collapse over per-run thresholds
// (ccdf_collapse.hpp), both with bootstrap intervals by strain blocks, the
// threshold scan, the collapsed curves, and the predicted spectrum exponent
// d - 1 - d_f from each (docs/physics.md section 6). All results are in the units
// of units.hpp (the runs' d_m); the catalogues stay in code units.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "avalanche/bootstrap.hpp"
#include "avalanche/ccdf_collapse.hpp"
#include "avalanche/collapse.hpp"
#include "avalanche/distributions.hpp"
#include "avalanche/event_catalogue.hpp"
#include "avalanche/drop_thresholds.hpp"
#include "avalanche/run_events.hpp"
#include "avalanche/threshold_scan.hpp"
#include "avalanche/units.hpp"

namespace granflow::avalanche {

struct FssaOptions {
  FitSettings fit;
  int bootstrap = 200;
  std::uint64_t seed = 1;
  double confidence = 0.95;
  std::size_t blocks = 10;  // bootstrap blocks of equal strain per run
  ThresholdOptions threshold;
  double merge_rise = 0;  // as loaded (LoadOptions), for the scan's labels
};

struct SizeGroup {
  double box_length = 0;                // L [2 R_S]
  double box_length_dm = 0;             // L [d_m]
  std::vector<std::size_t> runs;        // indices into the route's run list
  EventCatalogue events;                // pooled, code units
  std::vector<std::int64_t> event_run;  // per event: index into the route's run list
  Ccdf energy, stress;                  // Delta E [k_s d_m^2], Delta sigma [stress unit]
  Density density;                      // of Delta E, every bin with >= min_count events
};

struct RouteFit {
  CollapseFit best;
  BootstrapResult bootstrap;
};

struct RouteCcdfFit {
  CcdfFit best;
  CcdfBootstrap bootstrap;
};

// d - 1 - d_f and its interval from d_f's; NaN without a fit.
struct Predicted {
  double value, low, high;
};

struct RouteResult {
  std::string route;
  int dimension = 3;
  Units units;  // of every result below: the runs' common d_m
  std::vector<RunEvents> runs;
  std::vector<SizeGroup> sizes;          // ascending L
  std::vector<double> edges;             // common Delta E bin edges [k_s d_m^2]
  std::optional<RouteFit> fit;           // joint (tau, d_f), MD at the common threshold
  std::string fit_message;               // why there is no fit
  std::optional<RouteCcdfFit> ccdf_fit;  // the seed's d_f, MD at per-run thresholds
  Predicted predicted, predicted_ccdf;   // d - 1 - d_f from each fit
  // MD: the common cut and what it is made of [k_s (2R_S)^2]; AQS: NaN.
  double drop_threshold, threshold_multiple, largest_noise;
  std::vector<ScanPoint> scan;  // MD only
};

// The runs of one route (same dimension) into a result. Throws UsageError
// when no run has an event (naming the files).
RouteResult analyse_route(std::vector<RunEvents> runs, const FssaOptions& options);

// Splits loaded runs by route ("md" first, then "aqs"). Throws UsageError
// when dimensions or mean diameters differ, naming a file of each: one
// report has one length unit.
std::vector<std::vector<RunEvents>> split_by_route(std::vector<RunEvents> runs);

}  // namespace granflow::avalanche
