// The analysis output file: /analysis with the box, the snapshots and one
// group per accumulator (spectrum, correlation, pdf, vorticity, clusters[,
// fields]) with axes, values, the per-snapshot raw sums and the fits as
// attributes; /granflow/provenance with the options, the inputs and the code
// and dependency versions. And the summary JSON of the fitted numbers.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/pipeline.hpp"

namespace granflow::analysis {

struct OutputMeta {
  std::vector<std::string> inputs;
  std::vector<std::string> input_modes;
  std::string options_json;
  std::vector<std::pair<std::string, std::string>> provenance;
};

// Writes to a temporary file next to `path` and renames it over `path`
// (so a failure leaves no partial output). `pipeline` is finished.
void write_analysis_file(const std::filesystem::path& path, const Pipeline& pipeline, const OutputMeta& meta);

// Every accumulator's summary keys, the snapshot count and the timings.
nlohmann::json analysis_summary(const Pipeline& pipeline, double seconds);

}  // namespace granflow::analysis
