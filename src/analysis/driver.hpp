// `granflow analyze`: validates every input and option before any output,
// runs the pipeline over the snapshots of all inputs (pooled), writes the
// analysis file and the summary, and prints the fitted numbers.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/options.hpp"

namespace granflow::analysis {

struct AnalyzeRequest {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path output;        // empty: RUN.analysis.h5 next to the first input
  std::filesystem::path summary_json;  // empty: none
  std::string only;                    // comma-separated parts; empty: all
  AnalysisOptions options;
  std::set<std::string> lengths_given;  // length flags given on the command line (kept, not rescaled to d_m)
  int threads = 0;                     // 0: all cores
  bool overwrite = false, quiet = false;
  std::string command_line;
};

// The parts named by a comma-separated list; ConfigError naming --only
// for an unknown one.
std::set<std::string> parse_parts(const std::string& list);

std::filesystem::path default_output(const std::filesystem::path& first_input);

int run_analyze(AnalyzeRequest request);

}  // namespace granflow::analysis
