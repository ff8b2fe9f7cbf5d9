// From a validated Config to what the AQS driver runs with, plus the checks
// that need derived quantities. Errors are ConfigErrors naming the key.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "config/config.hpp"
#include "contact.hpp"
#include "minimisation/minimiser.hpp"
#include "minimisation/settings.hpp"

namespace granflow::aqs {

struct AqsSetup {
  Harmonic law;  // k; contact_law picks its form
  ContactLawKind contact_law = ContactLawKind::linear;
  minimisation::MinimiserSettings settings;       // the initial minimum (FIRE's random-start defaults)
  minimisation::MinimiserSettings step_settings;  // each strain step: the same test, FIRE tuned for near-minimum starts
  std::int64_t steps = 0;                         // full strain steps of the run
  // The adaptive step (aqs.max_strain_step > 0) moves by 2^j full steps from
  // multiples of 2^j, up to max_steps_per_move (the largest 2^j with
  // strain_step * 2^j <= max_strain_step).
  std::int64_t max_steps_per_move = 1;
};

// The smallest max_i |F_i| double precision resolves for contacts of
// stiffness k between particles of radius up to r_max: each pair force
// carries a rounding error ~ eps k (2 r_max), and a particle sums ~2d of
// them; 16 eps k (2 r_max) bounds that with margin.
double reachable_force_tolerance(double stiffness, double max_radius);

AqsSetup derive_aqs_setup(const Config& config, double max_radius);

}  // namespace granflow::aqs
