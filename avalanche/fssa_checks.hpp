// The checks of fssa's numeric options, in one place for the CLI and the
// Python module: each bad value is one UsageError naming the fssa flag.
#pragma once
#include "avalanche/fssa.hpp"
#include "avalanche/run_events.hpp"

namespace granflow::avalanche {

// steady_given: load.steady_strain was given (else NaN means each run's own).
void check_fssa_options(const LoadOptions& load, const FssaOptions& fssa, bool steady_given);

}  // namespace granflow::avalanche
