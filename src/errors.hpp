// granflow's error types, defined once; the CLI maps each to its exit code
// (src/cli/main.cpp).
#pragma once
#include <stdexcept>

namespace granflow {

// Bad usage: a config key, an option or a combination of inputs that cannot
// work. The message names the key, option or files and says what is allowed.
// The config layer calls it ConfigError.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The engine's own: a state that is no longer finite. Drivers add the step
// and what was kept.
struct NonFiniteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A minimisation that did not converge within its budget (or stalled).
struct MinimisationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace granflow
