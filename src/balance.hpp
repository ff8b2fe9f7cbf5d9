// Contiguous shares of a pass over [0, n) that follow each thread's
// measured speed. With two threads the particles split into two slabs, and
// the thread at the slab faces that reads the other's data runs slower
// (the second slab's force pass also recomputes the pairs reaching into it
// from the first across both faces): with
// equal shares the faster thread waits at every barrier. Only who computes
// which item moves, never the order of a sum, so no result changes.
//
// Use, by every thread of a team, between two barriers: s = shares.begin_pass(team, n),
// the work on [s.begin, s.end), then shares.end_pass(team, s, seconds).
// Each call reads the fractions the previous one wrote (two buffers,
// alternating: a thread writes only its own entry of the one not read now,
// and a barrier separates two passes), so all threads agree on the split.
// The buffer of pass k of a team is chosen by the team's id + k: the threads
// of a team agree on both, and a team started next (id + 1, as the MD step's
// team of one pass each) reads what the last pass of its predecessor wrote.
// (Counting passes alone from 0 in each team read, in a team of one pass, a
// buffer never written: the split stayed even.)
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>

#include "team.hpp"

namespace granflow {

class BalancedShares {
 public:
  static constexpr int kMaxThreads = 64;

  struct Share {
    std::int64_t begin = 0, end = 0;
    double fraction = 1;  // of the items, for the next pass's rate
  };

  Share begin_pass(const Team& team, std::int64_t n) {
    const int nt = team.size(), t = team.rank();
    if (nt == 1 || nt > kMaxThreads) {
      const auto [b, e] = team.share(n);
      return {b, e, 1.0 / nt};
    }
    if (team_[t] != team.id()) {  // a new team: its passes count from 0
      team_[t] = team.id();
      passes_[t] = 0;
    }
    const Buffer& last = buffer_[1 - written(team)];
    // New fractions, the same on every thread: shares proportional to each
    // thread's items per second in the last pass, half way from the old.
    std::array<double, kMaxThreads> fraction{};
    bool measured = last.threads == nt;
    for (int k = 0; k < nt && measured; ++k) measured = last.seconds[k] > 0 && last.fraction[k] > 0;
    if (!measured) {
      fraction.fill(1.0 / nt);
    } else {
      double rate_sum = 0;
      for (int k = 0; k < nt; ++k) rate_sum += last.fraction[k] / last.seconds[k];
      double sum = 0;
      for (int k = 0; k < nt; ++k) {
        const double target = last.fraction[k] / last.seconds[k] / rate_sum;
        fraction[k] = std::clamp(0.5 * (last.fraction[k] + target), 0.25 / nt, 1.0);
        sum += fraction[k];
      }
      for (int k = 0; k < nt; ++k) fraction[k] /= sum;
    }
    double before = 0;
    for (int k = 0; k < t; ++k) before += fraction[k];
    const auto at = [n](double f) { return std::min(n, std::int64_t(f * double(n) + 0.5)); };
    const std::int64_t begin = at(before), end = t + 1 == nt ? n : at(before + fraction[t]);
    return {begin, std::max(begin, end), fraction[t]};
  }

  // This thread's time for its share, for the next pass's split.
  void end_pass(const Team& team, const Share& s, double seconds) {
    const int nt = team.size(), t = team.rank();
    if (nt == 1 || nt > kMaxThreads) return;
    Buffer& next = buffer_[written(team)];
    next.fraction[t] = s.fraction;
    next.seconds[t] = seconds;
    if (team.leader()) next.threads = nt;
    ++passes_[t];
  }

 private:
  struct Buffer {
    int threads = 0;
    std::array<double, kMaxThreads> fraction{}, seconds{};
  };
  // The buffer this thread's current pass writes (the other one it reads).
  int written(const Team& team) const { return int((team.id() + std::uint64_t(passes_[team.rank()])) & 1); }

  std::array<Buffer, 2> buffer_{};
  // Per thread: the team it last worked in and its passes in that team.
  std::array<std::uint64_t, kMaxThreads> team_{};
  std::array<std::int64_t, kMaxThreads> passes_{};
};

}  // namespace granflow
