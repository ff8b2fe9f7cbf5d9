#include "avalanche/drop_thresholds.hpp"

#include <algorithm>

namespace granflow::avalanche {

double largest_noise(const std::vector<RunEvents>& runs) {
  double n = 0;
  for (const RunEvents& r : runs)
    if (r.route == "md") n = std::max(n, r.noise);
  return n;
}

double common_threshold(const std::vector<RunEvents>& runs, const ThresholdOptions& options) {
  return options.absolute ? *options.absolute : options.multiple * largest_noise(runs);
}

void apply_common_threshold(std::vector<RunEvents>& runs, double cut) {
  for (RunEvents& r : runs) {
    if (r.route != "md") continue;
    r.threshold = cut;
    r.events = drops_above(r.drops, cut);
  }
}

EventCatalogue own_threshold_events(const RunEvents& run) {
  return run.route == "md" ? drops_above(run.drops, run.own_threshold) : run.events;
}

}  // namespace granflow::avalanche
