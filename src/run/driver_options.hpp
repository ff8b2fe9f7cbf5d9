// What every driver (md, aqs) takes from its command line.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace granflow::run {

struct DriverOptions {
  std::filesystem::path config_file;   // empty = built-in defaults
  std::vector<std::string> overrides;  // "key=value", TOML values
  std::filesystem::path output;
  std::filesystem::path summary_json;  // empty = none
  int threads = 0;                     // 0 = OpenMP default
  bool resume = false;
  bool overwrite = false;
  bool quiet = false;
  std::string command_line;
};

}  // namespace granflow::run
