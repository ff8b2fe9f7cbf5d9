#include "avalanche/fssa_run.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "avalanche/drop_thresholds.hpp"
#include "avalanche/fssa.hpp"
#include "avalanche/measured_spectrum.hpp"
#include "avalanche/run_events.hpp"
#include "io/provenance.hpp"

namespace granflow::avalanche {

namespace {

std::size_t events_of(const std::vector<RunEvents>& runs) {
  std::size_t n = 0;
  for (const auto& r : runs) n += r.events.size();
  return n;
}

}  // namespace

FssaOutcome run_fssa(const FssaRequest& q) {
  std::vector<RunEvents> runs;
  for (const auto& path : q.runs) runs.push_back(load_run_events(path, q.load));
  std::vector<MeasuredSpectrum> measured;
  for (const auto& path : q.analysis) measured.push_back(read_measured_spectrum(path));

  FssaOutcome out;
  FssaReport& report = out.report;
  report.options = q.fssa;
  report.load = q.load;
  report.run_files = q.runs;
  report.analysis_files = q.analysis;
  report.measured = measured;
  report.provenance = io::provenance(q.command_line, 1);
  auto by_route = split_by_route(std::move(runs));  // one dimension, one d_m
  check_mean_diameter(measured, by_route.front().front().mean_diameter, by_route.front().front().path);
  // Each MD run's events are those above the route's one common cut.
  for (auto& route_runs : by_route) apply_common_threshold(route_runs, common_threshold(route_runs, q.fssa.threshold));
  for (const auto& route_runs : by_route)
    for (const auto& r : route_runs)
      if (r.events.size() == 0)
        out.notes.push_back(fmt::format("'{}' has no {} events in the steady state (strain > {}){}", r.path.string(),
                                        r.route, r.strain_start, r.route == "md" ? " above the drop threshold" : ""));
  const bool some_events =
      std::any_of(by_route.begin(), by_route.end(), [](const auto& rr) { return events_of(rr) > 0; });
  for (auto& route_runs : by_route) {
    // A route without any event is left out when another route has events
    // (e.g. AQS below jamming); with no events at all analyse_route says so.
    if (some_events && events_of(route_runs) == 0) {
      out.notes.push_back(fmt::format("{}: no events in any run; the route is left out", route_runs.front().route));
      continue;
    }
    report.routes.push_back(analyse_route(std::move(route_runs), q.fssa));
  }
  for (const auto& r : report.routes)
    if (!r.fit) out.notes.push_back(fmt::format("{}: {}; the CCDFs are still written", r.route, r.fit_message));
  return out;
}

}  // namespace granflow::avalanche
