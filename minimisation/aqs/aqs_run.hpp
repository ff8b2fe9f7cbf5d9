// `granflow aqs`: athermal quasistatic shear. Each step maps positions and
// offset affinely by aqs.strain_step and minimises U at fixed strain; energy
// drops are the events. Same conventions as `granflow md` (outputs,
// checkpoints, signals, resume, summary).
#pragma once
#include "run/driver_options.hpp"

namespace granflow::aqs {

// 0 finished, 130 stopped by a signal (after a checkpoint). Bad input
// throws ConfigError / IoError before any output is touched; a failed
// minimisation throws MinimisationError (NonFiniteError for a non-finite
// state) after checkpointing the last good state.
int run_aqs(const run::DriverOptions& options);

}  // namespace granflow::aqs
