// The format version of granflow's HDF5 files (run files, checkpoints),
// "major.minor" as an attribute of the /granflow group. Readers accept any
// minor of their own major and refuse other majors by name.
#pragma once
#include <string>

#include "io/h5.hpp"

namespace granflow::io {

inline constexpr int kFormatMajor = 2;
inline constexpr int kFormatMinor = 0;

// Writes /granflow (if missing) and its format_version attribute.
void write_format_version(hid_t file);

// Throws IoError naming `file_name` unless /granflow/format_version has the
// major version of this build. `what` says what the file was opened as.
void check_format_version(hid_t file, const std::string& file_name, const std::string& what);

}  // namespace granflow::io
