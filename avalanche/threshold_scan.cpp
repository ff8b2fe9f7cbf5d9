#include "avalanche/threshold_scan.hpp"

#include <limits>

#include "avalanche/ccdf_collapse.hpp"
#include "avalanche/collapse.hpp"
#include "avalanche/drop_thresholds.hpp"
#include "avalanche/size_samples.hpp"

namespace granflow::avalanche {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t count(const std::vector<SizeRuns>& sizes) {
  std::size_t n = 0;
  for (const auto& s : sizes)
    for (const auto& r : s.runs) n += r.size();
  return n;
}

ScanPoint scan_point(const std::vector<RunEvents>& runs, double m, double noise, bool merged, double merge_rise,
                     const FitSettings& fit) {
  ScanPoint p{m, m * noise, merged ? merge_rise : 0.0, 0, 0, kNaN, kNaN, kNaN, kNaN, kNaN};
  const auto drops = [merged](const RunEvents& r) -> const EventCatalogue& {
    return merged ? r.drops : r.drops_unmerged;
  };
  const double cut = p.threshold;
  // Blocks do not matter without a bootstrap: one per run.
  const auto common = with_events(size_samples(
      runs, [&](const RunEvents& r) { return drops_above(drops(r), cut); }, 1));
  const auto own = with_events(size_samples(
      runs, [&](const RunEvents& r) { return drops_above(drops(r), m * r.noise); }, 1));
  p.events = count(common);
  p.own_events = count(own);
  if (const auto f = fit_collapse(fit_curves(common, common_edges(common, fit.bins_per_decade), fit), fit.bounds)) {
    p.tau = f->tau;
    p.d_f = f->d_f;
    p.quality = f->quality;
  }
  if (const auto c = fit_ccdf_collapse(common, fit.bounds, fit.min_count)) p.d_f_ccdf = c->d_f;
  if (const auto c = fit_ccdf_collapse(own, fit.bounds, fit.min_count)) p.d_f_ccdf_own = c->d_f;
  return p;
}

}  // namespace

std::vector<ScanPoint> threshold_scan(const std::vector<RunEvents>& runs, const std::vector<double>& multiples,
                                      double merge_rise, const FitSettings& fit) {
  std::vector<ScanPoint> out;
  const double noise = largest_noise(runs);
  if (!(noise > 0)) return out;
  for (double m : multiples) out.push_back(scan_point(runs, m, noise, true, merge_rise, fit));
  if (merge_rise > 0)
    for (double m : multiples) out.push_back(scan_point(runs, m, noise, false, merge_rise, fit));
  return out;
}

}  // namespace granflow::avalanche
