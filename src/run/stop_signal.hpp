// SIGINT/SIGTERM ask a driver to stop cleanly: the loop polls requested(),
// writes a checkpoint and exits with 130. Installed for a scope, restored after.
#pragma once

namespace granflow::run {

class StopSignals {
 public:
  StopSignals();   // clears any earlier request and installs the handlers
  ~StopSignals();  // restores the previous handlers
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The signal received, or 0.
  static int requested();

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

// Exit code of a run stopped by a signal.
inline constexpr int kStoppedExitCode = 130;

// Thrown when a stop request ends a run in its preparation (a relaxation or
// minimisation of the start), before it wrote anything.
struct Interrupted {};

// For MinimiserSettings::interrupt: whether a stop was requested.
inline bool stop_requested() { return StopSignals::requested() != 0; }

}  // namespace granflow::run
