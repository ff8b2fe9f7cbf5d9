// Wall-clock intervals of the drivers' loops (throughput, checkpoint timer).
#pragma once
#include <chrono>

namespace granflow::run {

using WallClock = std::chrono::steady_clock;

inline double seconds_since(WallClock::time_point t) {
  return std::chrono::duration<double>(WallClock::now() - t).count();
}

}  // namespace granflow::run
