// The skeleton both drivers (md, aqs) share: the step loop with its progress
// line, stop requests and timed checkpoints, and the guarded run around it
// (signal handlers, a stop during the start, the summary JSON). A driver
// supplies only its state, its step and its summary.
#pragma once
#include <fmt/format.h>

#include <concepts>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "io/atomic_write.hpp"
#include "run/driver_context.hpp"
#include "run/progress.hpp"
#include "run/stop_signal.hpp"
#include "run/wall_clock.hpp"

namespace granflow::run {

// What the loop drives: steps counted from 0 to a total, each advancing
// the state (and writing its samples and frames), and a checkpoint save.
template <class S>
concept Stepper = requires(S s, const S cs) {
  { cs.step() } -> std::convertible_to<std::int64_t>;
  { cs.strain() } -> std::convertible_to<double>;  // shown by the progress line
  s.advance();
  s.save();
};

struct LoopTotals {
  std::int64_t steps_run = 0;  // by this process (a resume counts from its checkpoint)
  double wall_seconds = 0;     // of the loop, without the final checkpoint
  int exit_code = 0;           // 0, or kStoppedExitCode after a stop request
};

// Steps until `total`. A stop request checkpoints and ends the loop (exit
// code 130); otherwise a checkpoint every output.checkpoint_every wall
// seconds and one at the end.
template <Stepper S>
LoopTotals run_steps(S& s, const DriverContext& ctx, const char* label, std::int64_t total, std::int64_t particles) {
  Progress progress(label, total, particles, ctx.options.quiet);
  const double checkpoint_every = ctx.config.output.checkpoint_every;
  const auto start = WallClock::now();
  auto last_checkpoint = start;
  const std::int64_t first_step = s.step();
  LoopTotals t;
  while (s.step() < total) {
    s.advance();
    progress.update(s.step(), s.strain());
    if (StopSignals::requested()) {
      s.save();
      progress.finish();
      log_line(ctx.options,
               fmt::format("stopped by signal {} at step {}: checkpoint '{}' written; continue with --resume",
                           StopSignals::requested(), s.step(), ctx.checkpoint.string()));
      t.exit_code = kStoppedExitCode;
      break;
    }
    if (checkpoint_every > 0 && seconds_since(last_checkpoint) >= checkpoint_every) {
      s.save();
      last_checkpoint = WallClock::now();
    }
  }
  t.wall_seconds = seconds_since(start);
  t.steps_run = s.step() - first_step;
  progress.finish();
  if (t.exit_code == 0) s.save();
  return t;
}

// Runs `run` (returning a result with an exit_code) with SIGINT/SIGTERM
// taken as stop requests. A stop in the start (Interrupted, nothing written
// yet) exits 130 naming `start`; a finished run prints its summary, and
// summarise's JSON goes to --summary-json when given.
template <class Run, class Summarise>
int guarded_run(const DriverOptions& options, const char* start, Run run, Summarise summarise) {
  const StopSignals signals;
  std::optional<decltype(run())> r;
  try {
    r.emplace(run());
  } catch (const Interrupted&) {
    log_line(options, fmt::format("stopped by a signal during the {}; nothing was written", start));
    return kStoppedExitCode;
  }
  if (r->exit_code != 0) return r->exit_code;
  const nlohmann::json j = summarise(*r);
  if (!options.summary_json.empty()) io::write_text_atomically(options.summary_json, j.dump(2) + "\n");
  return 0;
}

}  // namespace granflow::run
