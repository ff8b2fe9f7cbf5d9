// The thread team of src/team.hpp: shares cover every index once, the
// barrier orders phases, one thread runs without an OpenMP region, and an
// exception in one thread reaches the caller without leaving the others
// waiting.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <vector>

#include "balance.hpp"
#include "team.hpp"

namespace granflow {
namespace {

TEST(Team, OneThreadRunsTheBodyDirectly) {
  ThreadCount one(1);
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
    ThreadCount t(threads);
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
    ThreadCount t(threads);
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
  ThreadCount t(2);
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
  ThreadCount t(2);
  std::atomic<int> inner_sizes{0};
  run_team([&](const Team&) { run_team([&](const Team& inner) { inner_sizes += inner.size(); }); });
  EXPECT_EQ(inner_sizes.load(), 2);
}

// Balanced shares: every pass covers [0, n) once, whatever the times
// reported, and the split moves work towards the thread reported faster.
TEST(BalancedShares, CoverEveryIndexOnceAndFollowTheSpeeds) {
  for (int threads : {2, 3}) {
    ThreadCount t(threads);
    BalancedShares shares;
    for (int team_run = 0; team_run < 3; ++team_run) {  // the state carries over between teams
      std::atomic<int> wrong{0};
      std::vector<std::int64_t> last_share(static_cast<std::size_t>(threads));
      std::vector<std::atomic<int>> hits(10007);
      run_team([&](const Team& team) {
        const std::int64_t n = 10007;
        for (int pass = 0; pass < 40; ++pass) {
          if (team.leader())
            for (auto& h : hits) h = 0;
          team.barrier();
          const auto s = shares.begin_pass(team, n);
          for (std::int64_t i = s.begin; i < s.end; ++i) ++hits[std::size_t(i)];
          // Thread 0 reports itself twice as slow per item as the others.
          const double per_item = team.rank() == 0 ? 2e-9 : 1e-9;
          shares.end_pass(team, s, per_item * double(s.end - s.begin) + 1e-12);
          if (pass == 39) last_share[std::size_t(team.rank())] = s.end - s.begin;
          team.barrier();
          if (team.leader())
            for (const auto& h : hits) wrong += h != 1;
        }
      });
      EXPECT_EQ(wrong.load(), 0) << threads << " threads, team run " << team_run;
      // Converged: thread 0 does about half the items of each other thread.
      const double expected = 10007.0 / (2.0 * threads - 1.0);
      EXPECT_NEAR(double(last_share[0]), expected, 0.05 * expected) << threads << " threads";
    }
  }
}

// The MD step's use: a new team every step, one pass in each. The split
// must still follow the speeds measured in the teams before (it once read,
// in every such team, a buffer no pass had written, and stayed even).
TEST(BalancedShares, ATeamOfOnePassFollowsTheTeamsBefore) {
  ThreadCount t(2);
  BalancedShares shares;
  constexpr std::int64_t n = 10000;
  std::vector<std::int64_t> share0(40);
  for (std::size_t step = 0; step < share0.size(); ++step)
    run_team([&](const Team& team) {
      const auto s = shares.begin_pass(team, n);
      if (team.leader()) share0[step] = s.end - s.begin;
      // Thread 0 reports itself three times as slow per item as thread 1.
      shares.end_pass(team, s, (team.rank() == 0 ? 3e-9 : 1e-9) * double(s.end - s.begin) + 1e-12);
    });
  EXPECT_EQ(share0.front(), n / 2);
  EXPECT_NEAR(double(share0.back()), n / 4.0, 0.05 * n / 4.0);
}

// Teams of different sizes started from different code (different body
// types) must still each restart the alternation, or a thread that missed
// a team reads the other buffer and the shares overlap or leave gaps.
TEST(BalancedShares, TeamsOfOtherSizesFromOtherCodeStillAgree) {
  BalancedShares shares;
  constexpr std::int64_t n = 999;
  std::vector<std::atomic<int>> hits(n);
  const auto one_pass = [&](const Team& team) {
    const auto s = shares.begin_pass(team, n);
    for (std::int64_t i = s.begin; i < s.end; ++i) ++hits[std::size_t(i)];
    shares.end_pass(team, s, (team.rank() + 1) * 1e-9 * double(s.end - s.begin) + 1e-12);  // unequal speeds
  };
  {
    ThreadCount t(3);
    run_team([&](const Team& team) { one_pass(team); });
  }
  {
    ThreadCount t(2);
    run_team([&](const Team& team) { one_pass(team); });
  }
  for (auto& h : hits) h = 0;
  {
    ThreadCount t(3);
    run_team([&](const Team& team) { one_pass(team); });
  }
  int wrong = 0;
  for (const auto& h : hits) wrong += h != 1;
  EXPECT_EQ(wrong, 0);
}

// The runs each size gets: both timed first, then the faster one, the
// slower tried again after 4 runs while close, after 64 once clearly slower.
std::vector<int> sizes_chosen(TeamSizeChoice& choice, int runs, double one_rate, double team_rate) {
  std::vector<int> sizes;
  for (int k = 0; k < runs; ++k) {
    const int size = choice.next(2);
    sizes.push_back(size);
    choice.record(size, (size > 1 ? team_rate : one_rate) * 1000, 1000);
  }
  return sizes;
}

TEST(TeamSizeChoice, TimesBothThenKeepsTheFasterAndRetriesTheOther) {
  TeamSizeChoice close;  // the team 10% faster: one thread retried every 4 runs, then 8
  const std::vector<int> c = sizes_chosen(close, 20, 1.0, 0.9);
  EXPECT_EQ(c, (std::vector<int>{2, 1, 2, 2, 2, 1, 2, 2, 2, 2, 2, 2, 2, 1, 2, 2, 2, 2, 2, 2}));
  TeamSizeChoice clear;  // the team 2x faster: after the first retry, not again for 64 runs
  const std::vector<int> s = sizes_chosen(clear, 70, 1.0, 0.5);
  EXPECT_EQ(std::count(s.begin(), s.end(), 1), 3);
  EXPECT_EQ(s[5], 1);
  EXPECT_EQ(s[69], 1);
  TeamSizeChoice alone;  // one thread faster: the team is retried after 4 runs
  const std::vector<int> a = sizes_chosen(alone, 8, 1.0, 1.1);
  EXPECT_EQ(a, (std::vector<int>{2, 1, 1, 1, 1, 2, 1, 1}));
  EXPECT_EQ(alone.preferred(2), 1);
  EXPECT_EQ(clear.preferred(2), 2);
}

}  // namespace
}  // namespace granflow
