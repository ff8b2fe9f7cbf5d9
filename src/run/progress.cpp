#include "run/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace granflow::run {

Progress::Progress(std::string label, std::int64_t total_steps, std::int64_t particles, bool quiet)
    : label_(std::move(label)), total_(total_steps), particles_(particles), quiet_(quiet), tty_(isatty(2) != 0) {
  start_ = last_ = std::chrono::steady_clock::now();
}

static std::string clock_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e8) return "--:--";
  const auto s = static_cast<long long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

void Progress::update(std::int64_t step, double strain) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (first_step_ < 0) {
    first_step_ = step;
    start_ = now;
  }
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_last < (tty_ ? 0.5 : 10.0) && step < total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = double(step - first_step_);
  const double rate = elapsed > 0 ? done * double(particles_) / elapsed : 0.0;
  const double eta = done > 0 ? elapsed * double(total_ - step) / done : -1.0;
  const std::string text = fmt::format("{}: step {}/{}  strain {:.4f}  {:.3g} atom-steps/s  ETA {}", label_, step,
                                       total_, strain, rate, clock_text(eta));
  if (tty_)
    std::fprintf(stderr, "\r%-100s", text.c_str());
  else
    std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (!quiet_ && tty_ && printed_) std::fprintf(stderr, "\n");
  printed_ = false;
}

}  // namespace granflow::run
