// Included by a test binary of tiny systems: it runs single-threaded from
// the start. Results do not depend on the thread count (deterministic
// sums), and on a shared 2-core machine OpenMP barriers for 2-64 particles
// cost more than the physics.
#pragma once
#include <omp.h>

namespace granflow::test_support {

[[maybe_unused]] inline const int kSingleThread = [] {
  omp_set_num_threads(1);
  return 1;
}();

}  // namespace granflow::test_support
