// Reads an initial state from any supported file, chosen by content:
// granflow run file (last frame) or checkpoint, LAMMPS data, extended XYZ.
#pragma once
#include <filesystem>

#include "io/records.hpp"

namespace granflow {

InitialState read_initial_state(const std::filesystem::path& file, int dimension);

}  // namespace granflow
