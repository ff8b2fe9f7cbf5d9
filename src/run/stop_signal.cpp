#include "run/stop_signal.hpp"

#include <atomic>
#include <csignal>

namespace granflow::run {
namespace {

// The one piece of global state: set by the handler, read by the loops.
std::atomic<int> g_stop_signal{0};
extern "C" void request_stop(int signal) { g_stop_signal = signal; }

}  // namespace

StopSignals::StopSignals() {
  g_stop_signal = 0;
  old_int_ = std::signal(SIGINT, request_stop);
  old_term_ = std::signal(SIGTERM, request_stop);
}

StopSignals::~StopSignals() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
}

int StopSignals::requested() { return g_stop_signal; }

}  // namespace granflow::run
