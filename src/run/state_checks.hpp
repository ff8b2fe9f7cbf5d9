// Checks of an initial state both drivers make before any output exists.
#pragma once
#include "config/config.hpp"

namespace granflow::run {

// Largest volume fraction a random start is allowed to have: the densest
// packing of equal spheres (3D) or disks (2D); beyond it no relaxation can
// remove the overlaps.
double max_volume_fraction(int dimension);

// Checks that the box holds the pair-list stencil: L >= 2 (2 R_L + skin).
void check_box_size(const Config& config, double box_length, double large_radius);

}  // namespace granflow::run

#include <optional>
#include <set>
#include <string>

#include "io/records.hpp"

namespace granflow::run {

// A random start's density (below max_volume_fraction) and the box of the
// start (random, or `from_file`) against the pair-list stencil.
void check_initial_state(const Config& config, const io::InitialState* from_file);

// The start of a fresh run: the file of system.initial (nullopt for
// "random"), after the checks above. The state keys not in `given` take the
// file's values (state_file_config.hpp).
std::optional<io::InitialState> load_initial_state(Config& config, const std::set<std::string>& given);

}  // namespace granflow::run
