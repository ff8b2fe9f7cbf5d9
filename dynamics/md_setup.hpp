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

namespace granflow {

struct MdSetup {
  SpringDashpot law;
  double collision_time = 0;  // t_c
  double time_unit = 0;       // t0 = eta / k_s
  double dt = 0;
  double gammadot = 0;        // shear.rate / t0
  ShearScheme scheme = ShearScheme::sllod;
  std::int64_t steps = 0;     // length of the shear run
  std::int64_t snapshot_interval = 0;  // steps between frames; 0 = last only
  std::vector<std::string> warnings;

  MdParameters parameters(double skin) const { return {law, dt, gammadot, scheme, skin}; }
};

// Largest volume fraction a random start is allowed to have: the densest
// packing of equal spheres (3D) or disks (2D); beyond it no relaxation can
// remove the overlaps.
double max_volume_fraction(int dimension);

MdSetup derive_md_setup(const Config& config);

// Checks that the box holds the pair-list stencil: L >= 2 (2 R_L + skin).
void check_box_size(const Config& config, double box_length, double large_radius);

}  // namespace granflow
