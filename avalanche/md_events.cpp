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

EventCatalogue detect_drops(const EnergySeries& s, const DropThreshold& threshold) {
  const std::size_t n = s.potential_energy.size();
  if (s.step.size() != n || s.time.size() != n || s.strain.size() != n || s.shear_stress.size() != n)
    throw std::invalid_argument("energy series: step, time, strain, potential_energy and shear_stress differ in length");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(s.potential_energy[i]) || !std::isfinite(s.shear_stress[i]) || !std::isfinite(s.strain[i]))
      throw std::invalid_argument(fmt::format("energy series: sample {} (step {}) is not finite", i, s.step[i]));
  if (!(threshold.absolute >= 0) || !(threshold.relative >= 0))
    throw std::invalid_argument("drop threshold: absolute and relative must be >= 0");
  const double cut = applied_threshold(s, threshold);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EventCatalogue events;
  std::size_t i = 0;
  while (i + 1 < n) {
    if (!(s.potential_energy[i + 1] < s.potential_energy[i])) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;  // the run is i..j, maximal
    while (j + 1 < n && s.potential_energy[j + 1] < s.potential_energy[j]) ++j;
    const double drop = s.potential_energy[i] - s.potential_energy[j];
    if (drop > cut) {
      events.step.push_back(s.step[i]);
      events.strain.push_back(s.strain[i]);
      events.energy_drop.push_back(drop);
      events.stress_drop.push_back(s.shear_stress[i] - s.shear_stress[j]);
      events.duration.push_back(s.time[j] - s.time[i]);
      events.strain_span.push_back(s.strain[j] - s.strain[i]);
      events.moved_particles.push_back(-1);
      events.participation_ratio.push_back(nan);
      events.radius_of_gyration.push_back(nan);
    }
    i = j;
  }
  return events;
}

}  // namespace granflow::avalanche
