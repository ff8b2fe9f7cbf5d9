// What `granflow analyze` prints: the progress over snapshots and the table
// of fitted numbers, one row per accumulator's quantity.
#pragma once
#include <chrono>
#include <cstddef>
#include <string>

#include "analysis/pipeline.hpp"

namespace granflow::cli {

// One updating line on a terminal, plain lines (at most every 5 s, and the
// last) otherwise.
class SnapshotProgressLine {
 public:
  explicit SnapshotProgressLine(bool quiet);
  void update(std::size_t done, std::size_t total, const std::string& where);

 private:
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
};

void print_analysis_table(const analysis::Pipeline& pipeline, double seconds);

}  // namespace granflow::cli
