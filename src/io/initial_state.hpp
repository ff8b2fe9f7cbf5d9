// Reads an initial state from any supported file, chosen by content:
// granflow run file (last frame) or checkpoint, LAMMPS data, extended XYZ.
#pragma once
#include <filesystem>

#include "io/records.hpp"

namespace granflow::io {

// `dimension`: the one a granflow file (run file, checkpoint) must hold, 0
// for the file's own; text formats (LAMMPS data, XYZ) are read in
// `text_dimension` (0: `dimension`). UsageError when a granflow file's
// dimension differs from a non-zero `dimension`.
InitialState read_initial_state(const std::filesystem::path& file, int dimension, int text_dimension = 0);

}  // namespace granflow::io
