// `granflow fssa` without its command line: loads the run files' events and
// the analysis files' measured exponents, splits the runs by route, cuts
// each MD route at its one common threshold, analyses every route that has
// events, and says in notes what was left out and why.
// src/cli/fssa_command.cpp owns the flags, the output files and the table.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "avalanche/fssa_output.hpp"

namespace granflow::avalanche {

struct FssaRequest {
  std::vector<std::filesystem::path> runs, analysis;
  LoadOptions load;
  FssaOptions fssa;
  std::string command_line;
};

struct FssaOutcome {
  FssaReport report;
  std::vector<std::string> notes;  // one line each: runs or routes without events, routes without a fit
};

// Throws IoError or UsageError naming the file for unreadable or mixed inputs.
FssaOutcome run_fssa(const FssaRequest& request);

}  // namespace granflow::avalanche
