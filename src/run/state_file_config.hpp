// The state file decides what it can (issue 26): when system.initial is a
// file, its dimension, particle count, volume fraction and size ratio are
// the file's. Keys the user left unset take the file's values (so the stored
// config records what was run); keys given and disagreeing are errors.
#pragma once
#include <array>
#include <set>
#include <string>

#include "config/config.hpp"
#include "io/records.hpp"

namespace granflow::run {

// The keys a state file decides.
inline constexpr std::array<const char*, 4> kStateFileKeys{"system.dimension", "system.particles",
                                                           "system.volume_fraction", "system.size_ratio"};

// Sets the state keys not in `given` from `state`; ConfigError naming the
// key, its value, the file and the file's value for a given key that differs.
void adopt_state_file(Config& config, const std::set<std::string>& given, const io::InitialState& state);

// On --resume of a run started from a file: the state keys not in `given`
// as the run stored them.
void adopt_stored_state_keys(Config& config, const std::set<std::string>& given, const Config& stored);

}  // namespace granflow::run
