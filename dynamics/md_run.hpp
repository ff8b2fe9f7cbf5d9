// `granflow md`: configure, prepare the initial state, run the sheared MD
// with sampling, frames, checkpoints and progress, then summarise.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace granflow {

struct MdRunOptions {
  std::filesystem::path config_file;     // empty = built-in defaults
  std::vector<std::string> overrides;    // "key=value", TOML values
  std::filesystem::path output = "granflow_md.h5";
  std::filesystem::path summary_json;    // empty = none
  int threads = 0;                       // 0 = OpenMP default
  bool resume = false;
  bool overwrite = false;
  bool quiet = false;
  std::string command_line;
};

// The checkpoint that belongs to a run file: RUN.h5 -> RUN.checkpoint.h5.
std::filesystem::path checkpoint_path_for(const std::filesystem::path& output);

// Returns the exit code: 0 finished, 130 interrupted by a signal (after a
// checkpoint). Bad input throws ConfigError / IoError before any output
// file is created or changed.
int run_md(const MdRunOptions& options);

}  // namespace granflow
