// Reading LAMMPS thermo logs (log.lammps) and `fix print` series files.
//
// A log holds the version line ("LAMMPS (29 Sep 2021 - Update 2)"), the
// echoed input commands and, for every `run`, a block of thermo rows under
// a header line of column names (thermo_style custom: "Step Time PotEng
// ..."; "Step" first) that ends at "Loop time of" or at the first line that
// is not a row of as many numbers (a log cut short ends its last block).
// WARNING lines inside a block are passed over. Of the echoed commands the
// reader keeps the last units, dimension, timestep, thermo_modify norm and
// the xy erate of a fix deform; a command line holding an unsubstituted
// variable ($) is passed over (LAMMPS echoes it again substituted).
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/io_error.hpp"

namespace granflow::io {

struct ThermoBlock {
  std::size_t header_line = 0;  // 1-based line of the column names
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> row_line;  // line of each row

  // Index of a column, or -1.
  int column(const std::string& name) const;
};

struct LammpsLog {
  std::string version;  // "29 Sep 2021 - Update 2"; empty when the log has no version line
  std::optional<std::string> units;
  std::optional<int> dimension;
  std::optional<double> timestep;  // the last timestep command
  std::optional<bool> norm;        // the last thermo_modify norm
  std::optional<double> erate;     // xy erate of the last fix deform that has one
  std::size_t erate_line = 0;
  std::vector<ThermoBlock> blocks;

  // Thermo output is normalised by the atom count: thermo_modify norm, or
  // LAMMPS's default (yes for lj units, no otherwise).
  bool normalised() const { return norm.value_or(units.value_or("lj") == "lj"); }
};

// Throws IoError naming the file when it cannot be read or has no thermo block.
LammpsLog read_lammps_log(const std::filesystem::path& file);

// A fix print file: "step value" rows ('#' starts a comment, e.g. LAMMPS's
// "# Fix print output for fix ID"). Throws IoError naming the file and line
// for a row that is not two numbers (an integer step first).
struct PrintSeries {
  std::vector<std::int64_t> step;
  std::vector<double> value;
  std::vector<std::size_t> line;
};
PrintSeries read_fix_print(const std::filesystem::path& file);

}  // namespace granflow::io
