#include "avalanche/md_events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace granflow::avalanche {

double step_noise(const std::vector<double>& energy) {
  if (energy.size() < 2) return 0.0;
  std::vector<double> d(energy.size() - 1);
  for (std::size_t i = 0; i + 1 < energy.size(); ++i) d[i] = std::abs(energy[i + 1] - energy[i]);
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  if (d.size() % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(d.begin(), mid);
  return 0.5 * (lower + upper);
}

double applied_threshold(const EnergySeries& series, const DropThreshold& threshold) {
  return std::max(threshold.absolute, threshold.relative * step_noise(series.potential_energy));
}

namespace {

double median_abs_increment(const std::vector<double>& energy, std::size_t first) {
  if (energy.size() < first + 2) return 0.0;
  return step_noise(std::vector<double>(energy.begin() + static_cast<std::ptrdiff_t>(first), energy.end()));
}

void check_series(const EnergySeries& s) {
  const std::size_t n = s.potential_energy.size();
  if (s.step.size() != n || s.time.size() != n || s.strain.size() != n || s.shear_stress.size() != n)
    throw std::invalid_argument(
        "energy series: step, time, strain, potential_energy and shear_stress differ in length");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(s.potential_energy[i]) || !std::isfinite(s.shear_stress[i]) || !std::isfinite(s.strain[i]))
      throw std::invalid_argument(fmt::format("energy series: sample {} (step {}) is not finite", i, s.step[i]));
}

void push_drop(EventCatalogue& events, const EnergySeries& s, std::size_t i, std::size_t j) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  events.step.push_back(s.step[i]);
  events.strain.push_back(s.strain[i]);
  events.energy_drop.push_back(s.potential_energy[i] - s.potential_energy[j]);
  events.stress_drop.push_back(s.shear_stress[i] - s.shear_stress[j]);
  events.duration.push_back(s.time[j] - s.time[i]);
  events.strain_span.push_back(s.strain[j] - s.strain[i]);
  events.moved_particles.push_back(-1);
  events.participation_ratio.push_back(nan);
  events.radius_of_gyration.push_back(nan);
}

}  // namespace

double steady_noise(const EnergySeries& s, double steady_strain) {
  // Strain grows along a run: the steady window is a suffix of the series.
  std::size_t first = 0;
  while (first < s.strain.size() && !(s.strain[first] > steady_strain)) ++first;
  return median_abs_increment(s.potential_energy, first);
}

EventCatalogue find_drops(const EnergySeries& s, double cut, double merge_rise) {
  check_series(s);
  if (!(cut >= 0) || !(merge_rise >= 0)) throw std::invalid_argument("drop threshold and merge rise must be >= 0");
  const std::vector<double>& u = s.potential_energy;
  const std::size_t n = u.size();
  // The maximal strictly decreasing runs [i, j].
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t i = 0; i + 1 < n;) {
    if (!(u[i + 1] < u[i])) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j + 1 < n && u[j + 1] < u[j]) ++j;
    runs.emplace_back(i, j);
    i = j;
  }
  EventCatalogue events;
  for (std::size_t r = 0; r < runs.size();) {
    auto [i, j] = runs[r++];
    // Between two runs U never falls, so u[next.first] - u[j] is the rise.
    while (merge_rise > 0 && r < runs.size() && u[runs[r].first] - u[j] < merge_rise && u[runs[r].second] < u[j])
      j = runs[r++].second;
    if (u[i] - u[j] > cut) push_drop(events, s, i, j);
  }
  return events;
}

EventCatalogue detect_drops(const EnergySeries& s, const DropThreshold& threshold) {
  check_series(s);
  if (!(threshold.absolute >= 0) || !(threshold.relative >= 0))
    throw std::invalid_argument("drop threshold: absolute and relative must be >= 0");
  return find_drops(s, applied_threshold(s, threshold));
}

}  // namespace granflow::avalanche
