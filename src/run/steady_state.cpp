#include "run/steady_state.hpp"

#include <fmt/format.h>

#include <cmath>

namespace granflow::run {

SteadyState steady_state(const std::vector<io::Sample>& samples, double steady_strain) {
  std::vector<double> sigma, pressure, z;
  for (const auto& s : samples)
    if (s.strain > steady_strain) {
      sigma.push_back(s.observables.shear_stress);
      pressure.push_back(s.observables.pressure);
      z.push_back(s.observables.coordination);
    }
  return {sigma.size(), block_average(sigma), block_average(pressure), block_average(z)};
}

void put_estimate(nlohmann::json& j, const char* name, const MeanEstimate& e) {
  const auto value = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  j[std::string("mean_") + name] = value(e.mean);
  j[std::string("mean_") + name + "_stderr"] = value(e.stderr_);
}

void print_steady_state(const SteadyState& s, double steady_strain) {
  if (s.samples == 0) {
    fmt::print("  no samples with strain > {} (output.steady_strain): no steady-state means\n", steady_strain);
    return;
  }
  fmt::print("  steady state (strain > {}, {} samples):\n", steady_strain, s.samples);
  fmt::print("    shear stress sigma = {:.6g} +- {:.2g}\n", s.shear_stress.mean, s.shear_stress.stderr_);
  fmt::print("    pressure p         = {:.6g} +- {:.2g}\n", s.pressure.mean, s.pressure.stderr_);
  fmt::print("    coordination Z     = {:.4f} +- {:.2g}\n", s.coordination.mean, s.coordination.stderr_);
}

}  // namespace granflow::run
