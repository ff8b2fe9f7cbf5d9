// FIRE on the engine's own arrays (EngineObjective lends them, fire.cpp
// steps them in place) against FIRE on a copy (the same objective behind a
// wrapper that lends nothing, so fire.cpp copies x in and the force out):
//  - both reach the same minimum (energy within 1e-10 relative, same
//    contacts) from a random start, with a small skin so that the list is
//    rebuilt (re-sorting the lent arrays) many times on the way;
//  - the in-place run skips most of the list's displacement tests, so a
//    missed rebuild would lose contacts: its final energy and forces must
//    equal those of a list built afresh at the returned positions;
//  - the particles' velocities are given back as they were, and the
//    returned x is the engine's final state.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "forces.hpp"
#include "minimisation/engine_objective.hpp"
#include "minimisation/minimiser.hpp"
#include "packing.hpp"

namespace granflow {
namespace {

// The objective without its arrays: FIRE takes the copying path.
class Copying final : public minimisation::Objective {
 public:
  explicit Copying(minimisation::Objective& inner) : inner_(inner) {}
  std::size_t particles() const override { return inner_.particles(); }
  int dimension() const override { return inner_.dimension(); }
  double evaluate(std::span<const double> x, std::span<double> f) override { return inner_.evaluate(x, f); }
  double max_step_hint() const override { return inner_.max_step_hint(); }
  std::optional<double> force_scale() const override { return inner_.force_scale(); }

 private:
  minimisation::Objective& inner_;
};

struct Relaxed {
  minimisation::MinimiserResult r;
  std::vector<double> x;
  Particles<3> p;
  std::int64_t builds = 0;
};

Relaxed relax(const Particles<3>& start, const Box<3>& box, bool in_place) {
  Relaxed out;
  out.p = start;
  Box<3> b = box;
  PairList<3> list(0.05, 2.0 * 0.7);
  list.rebuild(out.p, b, 0.0);
  minimisation::EngineObjective<3> engine(out.p, b, list, Harmonic{1.0}, 0.0);
  Copying copying(engine);
  out.x = engine.positions();
  minimisation::MinimiserSettings s;
  s.max_force_evaluations = 2000000;
  minimisation::Objective& o = in_place ? static_cast<minimisation::Objective&>(engine) : copying;
  out.r = minimisation::make_minimiser("fire")->minimise(o, out.x, s);
  out.builds = list.builds();
  return out;
}

TEST(FireInPlace, SameMinimumAsTheCopyingPathAndAFreshListAgrees) {
  const int n = 128;
  const Box<3> box{box_length_for<3>(n, 1.4, 0.68), 0.0};
  Particles<3> start = random_mixture<3>(n, 1.4, box, 5);
  for (std::size_t i = 0; i < start.size(); ++i) start.velocity[i] = Vec<3>{{0.1 * double(i), -1.0, 2.0}};
  const Relaxed a = relax(start, box, true), b = relax(start, box, false);
  ASSERT_EQ(a.r.status, minimisation::Status::converged);
  ASSERT_EQ(b.r.status, minimisation::Status::converged);
  EXPECT_GT(a.builds, 3);  // the lent arrays were re-sorted along the way
  EXPECT_NEAR(a.r.energy, b.r.energy, 1e-10 * b.r.energy);

  // A list built afresh at the returned state: the same energy and forces.
  Particles<3> fresh = a.p;
  Box<3> fb = box;
  PairList<3> list(0.05, 2.0 * 0.7);
  list.rebuild(fresh, fb, 0.0);
  const ContactSums<3> sums = energy_and_forces(fresh, fb, list, Harmonic{1.0});
  EXPECT_NEAR(sums.energy, a.r.energy, 1e-12 * a.r.energy);
  const std::vector<std::uint32_t> at = a.p.index_of_tag(), ft = fresh.index_of_tag();
  double worst = 0;
  for (std::size_t t = 0; t < fresh.size(); ++t)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(fresh.force[ft[t]][k] - a.p.force[at[t]][k]));
  EXPECT_LT(worst, 1e-13);

  // Velocities as they were; x is the engine's state (up to lattice shifts).
  for (std::size_t t = 0; t < a.p.size(); ++t) {
    EXPECT_EQ(a.p.velocity[at[t]], start.velocity[t]) << t;
    for (int k = 0; k < 3; ++k) {
      const double shift = (a.x[3 * t + k] - a.p.position[at[t]][k]) / box.L;
      EXPECT_NEAR(shift, std::round(shift), 1e-9) << t;
    }
  }
}

}  // namespace
}  // namespace granflow
