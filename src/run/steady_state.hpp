// Steady-state means of a run's series (strain > output.steady_strain) with
// block-average errors: the summary both drivers print and write.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "io/records.hpp"
#include "statistics.hpp"

namespace granflow::run {

struct SteadyState {
  std::size_t samples = 0;
  MeanEstimate shear_stress, pressure, coordination;
};

SteadyState steady_state(const std::vector<io::Sample>& samples, double steady_strain);

// Adds mean_<name> and mean_<name>_stderr (null where not defined).
void put_estimate(nlohmann::json& j, const char* name, const MeanEstimate& e);

// Prints the steady-state block of a summary.
void print_steady_state(const SteadyState& s, double steady_strain);

}  // namespace granflow::run
