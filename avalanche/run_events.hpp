// The events of one run file, whichever driver wrote it: AQS files carry
// their catalogue under /granflow/events; MD files are scanned for energy
// drops in /granflow/series (md_events.hpp). Only events at strain above
// `steady_strain` are kept (SCIENCE.md section 4: steady state).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "avalanche/event_catalogue.hpp"
#include "avalanche/md_events.hpp"

namespace granflow::avalanche {

struct RunEvents {
  std::filesystem::path path;
  std::string route;       // "md" or "aqs"
  int dimension = 3;
  double box_length = 0;   // L [2 R_S]
  std::int64_t particles = 0;
  double threshold = 0;    // MD: the drop threshold applied [k_s (2R_S)^2]; AQS: 0
  EventCatalogue events;
};

struct LoadOptions {
  DropThreshold threshold;
  double steady_strain = 1.0;
};

// Throws IoError naming the file for anything unreadable or of an unknown mode.
RunEvents load_run_events(const std::filesystem::path& path, const LoadOptions& options);

// The events of `all` with strain > steady_strain, in order.
EventCatalogue steady_events(const EventCatalogue& all, double steady_strain);

}  // namespace granflow::avalanche
