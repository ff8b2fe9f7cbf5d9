// The thread team of src/team.hpp: shares cover every index once, the
// barrier orders phases, one thread runs without an OpenMP region, and an
// exception in one thread reaches the caller without leaving the others
// waiting.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "team.hpp"

namespace granflow {
namespace {

struct Threads {  // sets the thread count for one test
  explicit Threads(int n) : before(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~Threads() { omp_set_num_threads(before); }
  int before;
};

TEST(Team, OneThreadRunsTheBodyDirectly) {
  Threads one(1);
  int calls = 0;
  run_team([&](const Team& team) {
    ++calls;
    EXPECT_EQ(team.size(), 1);
    EXPECT_TRUE(team.leader());
    EXPECT_FALSE(omp_in_parallel());
    team.barrier();  // a no-op alone
  });
  EXPECT_EQ(calls, 1);
}

TEST(Team, SharesCoverEveryIndexOnce) {
  for (int threads : {2, 3}) {
    Threads t(threads);
    for (std::int64_t n : {0, 1, 2, 7, 1000, 1001}) {
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
      std::atomic<int> size{0};
      run_team([&](const Team& team) {
        size = team.size();
        for_each_in_share(team, n, [&](std::int64_t i) { ++hits[std::size_t(i)]; });
      });
      EXPECT_EQ(size.load(), threads);
      for (std::int64_t i = 0; i < n; ++i) EXPECT_EQ(hits[std::size_t(i)].load(), 1) << "n " << n << " i " << i;
    }
  }
}

// Each round every thread writes its slot, then after the barrier checks
// that all slots hold this round's value: a barrier that let a thread
// through early would show an older round.
TEST(Team, BarrierSeparatesPhases) {
  for (int threads : {2, 3}) {
    Threads t(threads);
    std::vector<int> slot(std::size_t(threads), -1);
    std::atomic<int> wrong{0};
    run_team([&](const Team& team) {
      for (int round = 0; round < 20000; ++round) {
        slot[std::size_t(team.rank())] = round;
        team.barrier();
        for (int s : slot) wrong += s != round;
        team.barrier();
      }
    });
    EXPECT_EQ(wrong.load(), 0) << threads << " threads";
  }
}

TEST(Team, AnExceptionInOneThreadReachesTheCaller) {
  Threads t(2);
  std::atomic<int> reached_end{0};
  EXPECT_THROW(run_team([&](const Team& team) {
                 team.barrier();
                 if (team.rank() == 1) throw std::runtime_error("thread 1 fails");
                 for (int k = 0; k < 3; ++k) team.barrier();  // would wait for thread 1 forever
                 ++reached_end;
               }),
               std::runtime_error);
  EXPECT_EQ(reached_end.load(), 0);
  // The next team starts afresh.
  std::atomic<int> ran{0};
  run_team([&](const Team& team) {
    team.barrier();
    ++ran;
  });
  EXPECT_EQ(ran.load(), 2);
}

TEST(Team, ATeamInsideATeamRunsAlone) {
  Threads t(2);
  std::atomic<int> inner_sizes{0};
  run_team([&](const Team&) { run_team([&](const Team& inner) { inner_sizes += inner.size(); }); });
  EXPECT_EQ(inner_sizes.load(), 2);
}

}  // namespace
}  // namespace granflow
