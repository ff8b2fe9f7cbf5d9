// `granflow md`: configure, prepare the initial state, run the sheared MD
// with sampling, frames, checkpoints and progress, then summarise.
#pragma once
#include "run/driver_options.hpp"

namespace granflow::dynamics {

// Returns the exit code: 0 finished, 130 interrupted by a signal (after a
// checkpoint). Bad input throws ConfigError / IoError before any output
// file is created or changed.
int run_md(const run::DriverOptions& options);

}  // namespace granflow::dynamics
