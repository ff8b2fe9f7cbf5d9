#include "avalanche/fssa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "avalanche/size_samples.hpp"
#include "avalanche/units.hpp"
#include "errors.hpp"

namespace granflow::avalanche {
namespace {

std::string file_list(const std::vector<RunEvents>& runs, std::size_t max_names = 4) {
  std::string out;
  for (std::size_t i = 0; i < runs.size() && i < max_names; ++i) out += (i ? ", '" : "'") + runs[i].path.string() + "'";
  if (runs.size() > max_names) out += fmt::format(" and {} more", runs.size() - max_names);
  return out;
}

std::vector<double> energies_dm(const EventCatalogue& e, const Units& units) {
  std::vector<double> v;
  for (double x : e.energy_drop) v.push_back(units.energy(x));
  return v;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Predicted predicted(int d, double d_f, double d_f_low, double d_f_high) {
  return {d - 1 - d_f, d - 1 - d_f_high, d - 1 - d_f_low};
}

// The seed's estimator on each run's drops above its own cut; a bootstrap
// seed of its own so that it leaves the joint fit's replicates unchanged.
void fit_seed_estimator(RouteResult& result, const FssaOptions& options) {
  const auto sizes = with_events(size_samples(result.runs, own_threshold_events, options.blocks));
  const auto best = fit_ccdf_collapse(sizes, options.fit.bounds, options.fit.min_count);
  if (!best) return;
  RouteCcdfFit fit{*best, bootstrap_ccdf_collapse(sizes, options.fit.bounds, options.fit.min_count, options.bootstrap,
                                                  options.seed + 1, options.confidence)};
  result.predicted_ccdf = predicted(result.dimension, best->d_f, fit.bootstrap.d_f_low, fit.bootstrap.d_f_high);
  result.ccdf_fit = fit;
}

}  // namespace

std::vector<std::vector<RunEvents>> split_by_route(std::vector<RunEvents> runs) {
  for (const RunEvents& r : runs)
    if (r.dimension != runs.front().dimension)
      throw UsageError(fmt::format("mixed dimensions: '{}' is {}D but '{}' is {}D; give runs of one dimension",
                                   runs.front().path.string(), runs.front().dimension, r.path.string(), r.dimension));
  for (const RunEvents& r : runs)
    if (std::abs(r.mean_diameter - runs.front().mean_diameter) > 1e-9 * runs.front().mean_diameter)
      throw UsageError(
          fmt::format("mixed particle sizes: '{}' has mean diameter d_m = {:g} but '{}' has {:g}; the "
                      "report's lengths and energies are in d_m, so give runs of one size ratio",
                      runs.front().path.string(), runs.front().mean_diameter, r.path.string(), r.mean_diameter));
  std::vector<std::vector<RunEvents>> routes;
  for (const char* route : {"md", "aqs"}) {
    std::vector<RunEvents> of_route;
    for (RunEvents& r : runs)
      if (r.route == route) of_route.push_back(std::move(r));
    if (!of_route.empty()) routes.push_back(std::move(of_route));
  }
  return routes;
}

RouteResult analyse_route(std::vector<RunEvents> runs, const FssaOptions& options) {
  RouteResult result;
  result.route = runs.front().route;
  result.dimension = runs.front().dimension;
  result.units = Units{runs.front().mean_diameter};
  result.predicted = result.predicted_ccdf = {kNaN, kNaN, kNaN};
  result.drop_threshold = result.threshold_multiple = result.largest_noise = kNaN;
  std::stable_sort(runs.begin(), runs.end(),
                   [](const RunEvents& a, const RunEvents& b) { return a.box_length < b.box_length; });
  if (result.route == "md") {
    result.largest_noise = largest_noise(runs);
    result.drop_threshold = common_threshold(runs, options.threshold);
    if (!options.threshold.absolute) result.threshold_multiple = options.threshold.multiple;
    apply_common_threshold(runs, result.drop_threshold);
  }
  std::size_t total_events = 0;
  for (const RunEvents& r : runs) total_events += r.events.size();
  if (total_events == 0)
    throw UsageError(fmt::format(
        "no {} events in the steady state of any run ({}); check --steady-strain and, for MD, the drop thresholds",
        result.route, file_list(runs)));
  result.runs = std::move(runs);
  const int d = result.dimension;

  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const RunEvents& r = result.runs[i];
    if (result.sizes.empty() || !same_length(result.sizes.back().box_length, r.box_length)) {
      SizeGroup g;
      g.box_length = r.box_length;
      g.box_length_dm = result.units.length(r.box_length);
      result.sizes.push_back(std::move(g));
    }
    SizeGroup& g = result.sizes.back();
    g.runs.push_back(i);
    for (std::size_t e = 0; e < r.events.size(); ++e) {
      g.events.push_from(r.events, e);
      g.event_run.push_back(static_cast<std::int64_t>(i));
    }
  }
  // A size without events has no distribution; it is reported, not fitted.
  const std::vector<SizeRuns> fitted = with_events(size_samples(
      result.runs, [](const RunEvents& r) { return r.events; }, options.blocks));

  result.edges = common_edges(fitted, options.fit.bins_per_decade);
  for (SizeGroup& g : result.sizes) {
    const std::vector<double> e = energies_dm(g.events, result.units);
    std::vector<double> s;
    for (double x : g.events.stress_drop) s.push_back(result.units.stress(x, d));
    g.energy = ccdf(e);
    g.stress = ccdf(s);
    if (!result.edges.empty()) g.density = log_binned_density(e, result.edges, options.fit.min_count);
  }
  if (result.route == "md")
    result.scan = threshold_scan(result.runs, options.threshold.scan, options.merge_rise, options.fit);

  if (fitted.size() < 2) {
    result.fit_message = fitted.size() == result.sizes.size()
                             ? fmt::format("only one system size (L = {:.4g} d_m): the collapse fit needs two or more",
                                           result.sizes.front().box_length_dm)
                             : "fewer than two system sizes have events: the collapse fit needs two or more";
    return result;
  }
  fit_seed_estimator(result, options);
  const auto best = fit_collapse(fit_curves(fitted, result.edges, options.fit), options.fit.bounds);
  if (!best) {
    result.fit_message = "the scaled distributions of the sizes never overlap: no collapse to fit";
    return result;
  }
  RouteFit fit;
  fit.best = *best;
  fit.bootstrap = bootstrap_collapse(fitted, result.edges, options.fit, options.bootstrap, options.seed,
                                     options.confidence, Start{best->tau, best->d_f});
  result.fit = fit;
  result.predicted = predicted(d, best->d_f, fit.bootstrap.d_f_low, fit.bootstrap.d_f_high);
  return result;
}

}  // namespace granflow::avalanche
