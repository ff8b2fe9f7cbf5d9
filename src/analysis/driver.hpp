// `granflow analyze` without its command line: validates every input before
// any output, runs the pipeline over the snapshots of all inputs (pooled),
// and writes the analysis file and the summary. src/cli/analyze_command.cpp
// owns the flags, the progress line and the printed table.
#pragma once
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "analysis/options.hpp"
#include "analysis/pipeline.hpp"

namespace granflow::analysis {

struct AnalyzeRequest {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path output;        // empty: RUN.analysis.h5 next to the first input
  std::filesystem::path summary_json;  // empty: none
  AnalysisOptions options;
  std::set<std::string> lengths_given;  // length flags given on the command line (kept, not rescaled to d_m)
  bool overwrite = false;
  std::string command_line;
};

// Called after each snapshot: how many are done of how many, and which.
using SnapshotProgress = std::function<void(std::size_t done, std::size_t total, const std::string& where)>;

struct AnalyzeOutcome {
  Pipeline pipeline;  // finished
  std::filesystem::path output;
  double seconds = 0;
};

std::filesystem::path default_output(const std::filesystem::path& first_input);

AnalyzeOutcome run_analyze(AnalyzeRequest request, const SnapshotProgress& progress);

}  // namespace granflow::analysis
