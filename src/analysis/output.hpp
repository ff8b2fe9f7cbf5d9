// The analysis output file: /analysis/{pdf, spectrum, correlation,
// vorticity, clusters[, fields]} with axes, values, the per-snapshot raw
// sums and the fits as attributes; /granflow/provenance with the options,
// the inputs and the code and dependency versions.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "analysis/pipeline.hpp"

namespace granflow::analysis {

struct OutputMeta {
  std::vector<std::string> inputs;
  std::vector<std::string> input_modes;
  std::string options_json;
  std::vector<std::pair<std::string, std::string>> provenance;
};

// Writes to a temporary file next to `path` and renames it over `path`
// (so a failure leaves no partial output).
void write_analysis_file(const std::filesystem::path& path, const Analysis& analysis, const Results& results,
                         const OutputMeta& meta);

}  // namespace granflow::analysis
