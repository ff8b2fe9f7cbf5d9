// The one exception type of the file I/O layer (xyz, LAMMPS data, H5MD).
#pragma once
#include <stdexcept>

namespace granflow::io {

// Thrown for unreadable, malformed or unwritable files. The message is one
// line: the file, the line number where relevant, what is wrong and what is
// expected.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace granflow::io
