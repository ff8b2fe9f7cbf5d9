// ChosenTeam (L-BFGS's and gradient flow's team size): each minimisation
// runs capped at the chosen size, the faster size is kept, and runs too
// short to tell are not timed. A stand-in minimisation sleeps 30 ms on two
// threads and 3 ms on one (a margin no scheduler delay closes), so one
// thread is the faster here.
#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <thread>
#include <vector>

#include "chosen_team.hpp"

namespace granflow::minimisation {
namespace {

std::vector<int> sizes_of_runs(ChosenTeam& team, int runs, std::int64_t evaluations) {
  std::vector<int> sizes;
  for (int k = 0; k < runs; ++k) {
    team.run([&] {
      const int size = omp_get_max_threads();
      sizes.push_back(size);
      std::this_thread::sleep_for(std::chrono::microseconds(size > 1 ? 30000 : 3000));
      MinimiserResult r;
      r.force_evaluations = evaluations;
      return r;
    });
  }
  return sizes;
}

TEST(ChosenTeam, CapsEachRunAndKeepsTheFasterSize) {
  const ThreadCount two(2);
  ChosenTeam team;
  EXPECT_EQ(team.preferred(2), 2);
  EXPECT_EQ(sizes_of_runs(team, 5, 100), (std::vector<int>{2, 1, 1, 1, 1}));
  EXPECT_EQ(team.preferred(2), 1);
  EXPECT_EQ(omp_get_max_threads(), 2);  // the cap ends with the run
}

TEST(ChosenTeam, ShortRunsAreNotTimed) {
  const ThreadCount two(2);
  ChosenTeam team;
  EXPECT_EQ(sizes_of_runs(team, 3, TeamSizeChoice::kFewestTimed - 1), (std::vector<int>{2, 2, 2}));
  EXPECT_EQ(team.preferred(2), 2);
}

}  // namespace
}  // namespace granflow::minimisation
