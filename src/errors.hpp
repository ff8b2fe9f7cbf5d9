// The engine's own error: a state that is no longer finite. Drivers add the
// step and what was kept; the CLI maps it to its exit code.
#pragma once
#include <stdexcept>

namespace granflow {

struct NonFiniteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace granflow

namespace granflow {

// A minimisation that did not converge within its budget (or stalled).
struct MinimisationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace granflow
