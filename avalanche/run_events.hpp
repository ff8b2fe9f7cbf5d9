// The events of one run file, whichever driver wrote it: AQS files carry
// their catalogue under /granflow/events; MD files are scanned for energy
// drops in /granflow/series (md_events.hpp). Only events at strain above
// `steady_strain` are kept (docs/physics.md section 4: steady state). An MD run
// keeps every drop (no cut) beside the events above its own relative cut, so
// that fssa can cut all runs of a collapse at one common threshold later
// (drop_thresholds.hpp).
#pragma once
#include <limits>
#include <cstdint>
#include <filesystem>
#include <string>

#include "avalanche/event_catalogue.hpp"
#include "avalanche/md_events.hpp"

namespace granflow::avalanche {

struct RunEvents {
  std::filesystem::path path;
  std::string route;  // "md" or "aqs"
  int dimension = 3;
  double box_length = 0;     // L [2 R_S]
  double mean_diameter = 0;  // d_m = R_S + R_L [2 R_S], from the file's radii
  std::int64_t particles = 0;
  double threshold = 0;           // MD: the drop threshold of `events` [k_s (2R_S)^2]; AQS: 0
  EventCatalogue events;          // the events counted (MD: above `threshold`)
  double noise = 0;               // MD: median |dU| of the steady window [k_s (2R_S)^2]; AQS: 0
  double own_threshold = 0;       // MD: relative_threshold x noise, the run's own cut; AQS: 0
  double strain_start = 0;        // the steady window's start (steady_strain)
  double strain_end = 0;          // the last strain of the run: the steady window's end
  EventCatalogue drops;           // MD: every steady drop, no cut (merged as asked); AQS: = events
  EventCatalogue drops_unmerged;  // MD with merge_rise > 0: every steady drop, none merged
};

struct LoadOptions {
  double relative_threshold = 8.0;  // MD: `events` are the drops above this x `noise`
  // Only events at strain above this count; NaN: each run's own
  // output.steady_strain (from its stored config), so MD and AQS runs can
  // start their steady states at different strains.
  double steady_strain = std::numeric_limits<double>::quiet_NaN();
  double merge_rise = 0.0;  // MD: join drops across rises below this x `noise`
};

// An MD run's noise, drops and events from its series (load_run_events
// after reading the file). Throws std::invalid_argument for a bad series.
void detect_md_events(RunEvents& run, const EnergySeries& series, const LoadOptions& options);

// Throws IoError naming the file for anything unreadable or of an unknown mode.
RunEvents load_run_events(const std::filesystem::path& path, const LoadOptions& options);

// The events of `all` with strain > steady_strain, in order.
EventCatalogue steady_events(const EventCatalogue& all, double steady_strain);

// The events of `all` with energy_drop > cut, in order.
EventCatalogue drops_above(const EventCatalogue& all, double cut);

}  // namespace granflow::avalanche
