// Progress of long work: a self-updating line on a terminal, plain log lines
// (every ~10 s) otherwise, nothing when quiet.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace granflow::run {

class Progress {
 public:
  Progress(std::string label, std::int64_t total_steps, std::int64_t particles, bool quiet);
  // Called often; prints only when due.
  void update(std::int64_t step, double strain);
  // Ends the terminal line.
  void finish();

 private:
  std::string label_;
  std::int64_t total_, particles_, first_step_ = -1;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace granflow::run
