// The fssa analysis of many runs: group by route and system size L, the
// CCDFs of Delta E and Delta sigma per L, the joint (tau, d_f) collapse fit
// with bootstrap intervals, the collapsed curves, and the predicted
// spectrum exponent d - 1 - d_f (SCIENCE.md section 6). All results are in
// the units of units.hpp (d_m); the catalogues stay in code units.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "avalanche/bootstrap.hpp"
#include "avalanche/collapse.hpp"
#include "avalanche/distributions.hpp"
#include "avalanche/event_catalogue.hpp"
#include "avalanche/run_events.hpp"

namespace granflow::avalanche {

struct FssaOptions {
  FitSettings fit;
  int bootstrap = 200;
  std::uint64_t seed = 1;
  double confidence = 0.95;
};

struct SizeGroup {
  double box_length = 0;          // L [2 R_S]
  double box_length_dm = 0;       // L [d_m]
  std::vector<std::size_t> runs;  // indices into the route's run list
  EventCatalogue events;          // pooled, code units
  std::vector<std::int64_t> event_run;  // per event: index into the route's run list
  Ccdf energy, stress;            // Delta E [k_s d_m^2], Delta sigma [stress unit]
  Density density;                // of Delta E, every bin with >= min_count events
};

struct RouteFit {
  CollapseFit best;
  BootstrapResult bootstrap;
};

struct RouteResult {
  std::string route;
  int dimension = 3;
  std::vector<RunEvents> runs;
  std::vector<SizeGroup> sizes;   // ascending L
  std::vector<double> edges;      // common Delta E bin edges [k_s d_m^2]
  std::optional<RouteFit> fit;
  std::string fit_message;        // why there is no fit
  double predicted_spectrum_exponent;  // d - 1 - d_f, NaN without a fit
};

// The runs of one route (same dimension) into a result. Throws ConfigError
// when no run has an event (naming the files).
RouteResult analyse_route(std::vector<RunEvents> runs, const FssaOptions& options);

// Splits loaded runs by route ("md" first, then "aqs"). Throws ConfigError
// when dimensions differ, naming a file of each.
std::vector<std::vector<RunEvents>> split_by_route(std::vector<RunEvents> runs);

}  // namespace granflow::avalanche
