// A state that goes non-finite is caught in the step where it happens: the
// drift pass sees the NaN displacement (std::max alone would drop it) and
// forces the rebuild, whose check names the particle by tag.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dynamics/md_system.hpp"
#include "packing.hpp"

namespace granflow {
namespace {

template <int D>
void nan_is_caught_in_its_own_step() {
  dynamics::MdParameters par;
  par.law = SpringDashpot::from_restitution(1.0, 0.7);
  par.dt = par.law.collision_time() / 50;
  par.gammadot = 1e-3;
  const int n = 200;
  Box<D> box{box_length_for<D>(n, 1.4, D == 3 ? 0.6 : 0.8), 0.0};
  dynamics::MdSystem<D> s(random_mixture<D>(n, 1.4, box, 5), box, par);
  s.start();
  for (int k = 0; k < 20; ++k) s.advance(false);
  const std::size_t victim = 17;
  const std::int64_t tag = s.particles().tag[victim];
  s.particles().velocity[victim][0] = std::numeric_limits<double>::quiet_NaN();
  const std::int64_t before = s.step();
  try {
    s.advance(false);
    FAIL() << "a NaN velocity went through a step unnoticed";
  } catch (const NonFiniteError& e) {  // the engine's own error: the CLI exits 4
    EXPECT_NE(std::string(e.what()).find("particle " + std::to_string(tag) + " (tag)"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.step(), before + 1) << "caught in the step that made it";
}

TEST(MdStep, NonFinitePositionIsCaughtInItsOwnStep3D) { nan_is_caught_in_its_own_step<3>(); }
TEST(MdStep, NonFinitePositionIsCaughtInItsOwnStep2D) { nan_is_caught_in_its_own_step<2>(); }

}  // namespace
}  // namespace granflow
