// From a validated Config to the numbers the MD driver runs with, plus the
// checks that need derived quantities (t_c, L). Errors are ConfigErrors
// naming the key to change.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "contact.hpp"
#include "dynamics/md_system.hpp"

namespace granflow::dynamics {

struct MdSetup {
  SpringDashpot law;  // k and eta, of either law (contact_law)
  ContactLawKind contact_law = ContactLawKind::linear;
  double collision_time = 0;  // t_c
  double time_unit = 0;       // t0 = eta / k_s
  double dt = 0;
  double gammadot = 0;  // shear.rate / t0
  ShearScheme scheme = ShearScheme::sllod;
  std::int64_t steps = 0;              // length of the shear run
  std::int64_t snapshot_interval = 0;  // steps between frames; 0 = last only
  std::vector<std::string> warnings;

  MdParameters parameters(double skin) const { return {law, dt, gammadot, scheme, skin, contact_law}; }
};

MdSetup derive_md_setup(const Config& config);

}  // namespace granflow::dynamics
