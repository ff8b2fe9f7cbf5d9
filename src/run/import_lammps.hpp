// `granflow import lammps`: a LAMMPS text dump (and its thermo log or a fix
// print series) as a granflow md run file that analyze, fssa, export and
// report read like one of granflow's own. docs/importing_lammps.md says
// what is converted and how.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace granflow::run {

struct LammpsImportOptions {
  std::filesystem::path dump, log, series, output;
  bool overwrite = false;
  bool allow_gaps = false;               // frames need not come at one step interval
  int dimension = 0;                     // 0: the log's dimension command, else 3 when the dump has z columns
  std::string length_unit = "1";         // the dump's length of granflow's unit 2 R_S, or "small-diameter"
  double time_unit = 1;                  // the dump's time of granflow's unit sqrt(m / k_s)
  double energy_unit = 0;                // the dump's energy of k_s (2 R_S)^2; 0 = length_unit^2 (k_s = 1)
  std::optional<double> rate;            // gammadot in the dump's 1/time; else the log's fix deform xy erate
  std::optional<double> timestep;        // in the dump's time; else the log's timestep
  std::string velocities = "remap-v";    // remap-v | sllod | remap-x (lab frame) | nonaffine
  std::string energy_column = "PotEng";  // thermo column of the potential energy
  std::string energy_per_atom = "auto";  // auto | yes | no
  std::optional<double> initial_strain;  // strain of the first frame; else its tilt xy / L
  double restitution = 0.7;              // stored as contact.restitution; sets t0 = eta / k_s of shear.rate
  double steady_strain = 1.0;            // stored as output.steady_strain
  std::string command_line;
};

struct LammpsImportSummary {
  int dimension = 3;
  std::int64_t particles = 0, frames = 0, samples = 0;
  std::int64_t first_step = 0, last_step = 0;
  double box_length = 0, first_strain = 0, last_strain = 0;
  std::vector<std::string> notes;  // what the import assumed or could not know
};

// Throws IoError (bad or inconsistent files, naming file and line) or
// ConfigError (bad option values, naming the option). Writes the output
// atomically; nothing is left on an error.
LammpsImportSummary import_lammps(const LammpsImportOptions& options);

}  // namespace granflow::run
