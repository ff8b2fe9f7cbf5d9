// A team of threads for loops that synchronise often. On this kind of
// machine (a VM) every OpenMP barrier costs a system call: libgomp's last
// arriving thread always wakes the others through the kernel, even in a
// team of one (~1.2 us here). A loop of many short passes (a minimiser
// step: ~40 us at N = 1024) then spends much of its time in the kernel. So:
//   - with one thread allowed, run_team() calls the body directly, with no
//     OpenMP region at all;
//   - otherwise it opens one region, and Team::barrier() is a spinning
//     barrier that sleeps (futex) only after a bounded spin (~100 us by
//     default), so an oversubscribed machine does not burn its cores
//     (OMP_WAIT_POLICY sets the spin, as it does OpenMP's).
// Team::share() splits [0, n) into contiguous static ranges; as with
// schedule(static), what a thread computes never changes a result that is
// summed in a fixed order.
#pragma once
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string_view>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace granflow {

class SpinBarrier {
 public:
  explicit SpinBarrier(int size) : size_(size) {}

  // Thrown in the threads waiting at a barrier that another thread broke.
  struct Broken {};

  void wait() {
    // broken_ is set before the generation moves on: a thread that read the
    // moved generation sees it, one that read the old one is woken.
    const unsigned gen = generation_.load(std::memory_order_seq_cst);
    if (broken_.load(std::memory_order_seq_cst)) throw Broken{};
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == size_) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(gen + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) generation_.notify_all();
    } else {
      spin_then_sleep(gen);
    }
    if (broken_.load(std::memory_order_acquire)) throw Broken{};
  }

  // A thread that leaves the team by an exception releases the others for
  // good: their wait() throws Broken.
  void break_for_all() {
    broken_.store(true, std::memory_order_seq_cst);
    generation_.fetch_add(1, std::memory_order_seq_cst);
    generation_.notify_all();
  }

 private:
  // How long a waiting thread spins before it sleeps, after OpenMP's own
  // setting: OMP_WAIT_POLICY=passive sleeps at once, active spins ~2 ms,
  // and unset ~100 us. A sleep costs ~35 us of wake-up here (a VM), more
  // than a whole force evaluation at N = 4096 on two threads, so the
  // default spins longer than any wait inside a minimisation on a quiet
  // machine (an unbalanced pass waits a few us), yet a thread whose partner
  // lost its core sleeps soon. (A count of 256 pauses, ~5 us, slept on
  // most barriers of an N = 4096 AQS step: two threads were slower than one.)
  static std::int64_t spin_nanoseconds() {
    static const std::int64_t ns = [] {
      const char* policy = std::getenv("OMP_WAIT_POLICY");
      const std::string_view p = policy ? policy : "";
      if (p == "passive" || p == "PASSIVE") return std::int64_t(0);
      if (p == "active" || p == "ACTIVE") return std::int64_t(2'000'000);
      return std::int64_t(100'000);
    }();
    return ns;
  }

  void spin_then_sleep(unsigned gen) {
    if (const std::int64_t budget = spin_nanoseconds(); budget > 0) {
      const auto start = std::chrono::steady_clock::now();
      for (;;) {
        // The clock is read once per 64 pauses (~1 us): cheap beside them.
        for (int k = 0; k < 64; ++k) {
          if (generation_.load(std::memory_order_acquire) != gen) return;
          pause();
        }
        if (std::chrono::steady_clock::now() - start > std::chrono::nanoseconds(budget)) break;
      }
    }
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (generation_.load(std::memory_order_seq_cst) == gen) generation_.wait(gen, std::memory_order_seq_cst);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
  }

  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
  }

  const int size_;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
  alignas(64) std::atomic<int> sleepers_{0};
  std::atomic<bool> broken_{false};
};

class Team {
 public:
  Team(int rank, int size, SpinBarrier* barrier, std::uint64_t id = 0)
      : rank_(rank), size_(size), barrier_(barrier), id_(id) {}

  // A team of one: the calling thread alone.
  static Team alone() { return Team(0, 1, nullptr); }

  int rank() const { return rank_; }
  // Different for every team run_team() starts (0 for a team of one).
  std::uint64_t id() const { return id_; }
  int size() const { return size_; }
  bool leader() const { return rank_ == 0; }

  // This thread's contiguous part [begin, end) of [0, n).
  std::pair<std::int64_t, std::int64_t> share(std::int64_t n) const {
    return {n * rank_ / size_, n * (rank_ + 1) / size_};
  }

  // Every thread of the team waits here for all the others.
  void barrier() const {
    if (size_ > 1) barrier_->wait();
  }

 private:
  int rank_, size_;
  SpinBarrier* barrier_;
  std::uint64_t id_;
};

namespace detail {
// One counter for the whole program (a static inside run_team would be one
// per body type, and two teams could share an id).
inline std::uint64_t next_team_id() {
  static std::atomic<std::uint64_t> teams{0};
  return ++teams;
}
}  // namespace detail

// The most threads a team started here can have: one inside a parallel
// region, else omp_get_max_threads() within the thread limit (the "full"
// size the team-size choices weigh against one thread).
inline int full_team_size() { return omp_in_parallel() ? 1 : std::min(omp_get_max_threads(), omp_get_thread_limit()); }

// body(team) on every thread of a team of up to min(omp_get_max_threads(),
// max_threads) threads (one, without an OpenMP region, when only one is
// allowed or when called inside a parallel region). An exception in any
// thread ends the team and is rethrown here (the first one, if several
// threads throw).
template <class Body>
void run_team(Body&& body, int max_threads = std::numeric_limits<int>::max()) {
  const int threads = omp_in_parallel() ? 1 : std::min(omp_get_max_threads(), max_threads);
  if (threads <= 1) {
    Team team = Team::alone();
    body(team);
    return;
  }
  // With dynamic adjustment off, the runtime grants what was asked within
  // the thread limit; otherwise ask it once what it grants.
  int size = std::min(threads, omp_get_thread_limit());
  if (omp_get_dynamic()) {
#pragma omp parallel num_threads(size)
    {
#pragma omp single
      size = omp_get_num_threads();
    }
  }
  SpinBarrier barrier(size);
  const std::uint64_t id = detail::next_team_id();
  std::exception_ptr failure;
#pragma omp parallel num_threads(size)
  {
    Team team(omp_get_thread_num(), size, &barrier, id);
    try {
      body(team);
    } catch (const SpinBarrier::Broken&) {
      // another thread failed first
    } catch (...) {
#pragma omp critical(granflow_team_failure)
      if (!failure) failure = std::current_exception();
      barrier.break_for_all();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

// The size of a team that runs the same kind of work again and again (a
// minimiser, once per AQS step): the full team or one thread, whichever
// took less time per unit of work when last measured. Results do not depend
// on it (a team's sums are thread-count invariant), only the time does, and
// the break-even moves with N and with the machine's load: on this 2-core
// VM at a load of 10-15 (other builds) a FIRE evaluation at N = 2048 took
// 0.13 ms on one thread and 0.3-1.4 ms on a team of two, each barrier
// waiting for a partner that had lost its core. So no fixed threshold in N
// holds, and the choice is measured as the run goes: the first two runs
// the caller records (it leaves out runs shorter than kFewestTimed) time both
// sizes, then the slower one is tried again after 4 runs, 8, 16, ... up to
// 64 while it keeps losing (every 4 again once it wins; after 64 at once
// when it lost by more than kClearMargin).
class TeamSizeChoice {
 public:
  // The size for the next run, given the full team's size.
  int next(int full) {
    if (full <= 1) return 1;
    if (rate_[1] <= 0) return full;
    if (rate_[0] <= 0) return 1;
    const int best = rate_[0] <= rate_[1] ? 0 : 1;
    if (--until_retry_ > 0) return best == 0 ? 1 : full;
    return best == 0 ? full : 1;
  }

  // A run on `size` threads took `seconds` for `work` units (> 0).
  void record(int size, double seconds, double work) {
    if (!(work > 0) || !(seconds >= 0)) return;
    const int k = size > 1 ? 1 : 0;
    const double rate = seconds / work;
    const bool known = rate_[0] > 0 && rate_[1] > 0;
    const bool retry = known && until_retry_ <= 0;
    if (!retry) {  // the size in use: smoothed
      rate_[k] = rate_[k] > 0 ? 0.5 * (rate_[k] + rate) : rate;
      if (!known && rate_[0] > 0 && rate_[1] > 0) until_retry_ = interval_;
      return;
    }
    const bool won = rate < rate_[1 - k];
    rate_[k] = rate;  // the retried size: its newest figure
    // A clear loss is not retried soon: each retry of a size that is 2x
    // slower costs a whole run at half speed.
    const bool clear_loss = rate > kClearMargin * rate_[1 - k];
    interval_ = won ? kFirstInterval : clear_loss ? kLongestInterval : std::min(2 * interval_, kLongestInterval);
    until_retry_ = interval_;
  }

  // The size that is faster by the figures so far (the full team until
  // both are measured), without counting a run.
  int preferred(int full) const {
    if (full <= 1 || rate_[0] <= 0 || rate_[1] <= 0) return std::max(1, full);
    return rate_[0] <= rate_[1] ? 1 : full;
  }

  // Seconds per unit of work measured for one thread and for the full team (0: not yet).
  double rate(bool full) const { return rate_[full ? 1 : 0]; }

  // Runs of fewer units than this tell little but what a team costs to
  // start (the first also creates the threads: 0.6 ms, the time of 8 FIRE
  // evaluations at N = 4096): callers leave them out.
  static constexpr std::int64_t kFewestTimed = 48;

 private:
  static constexpr int kFirstInterval = 4, kLongestInterval = 64;
  static constexpr double kClearMargin = 1.25;
  double rate_[2] = {0, 0};
  int interval_ = kFirstInterval, until_retry_ = 0;
};

// Exactly n threads (n >= 1) for the OpenMP regions and teams started in
// this scope, the count before restored after (tests, benchmarks, the
// Python module's threads=); n <= 0 leaves the count as it is.
class ThreadCount {
 public:
  explicit ThreadCount(int n) : saved_(omp_get_max_threads()) {
    if (n >= 1) omp_set_num_threads(n);
  }
  ~ThreadCount() { omp_set_num_threads(saved_); }
  ThreadCount(const ThreadCount&) = delete;
  ThreadCount& operator=(const ThreadCount&) = delete;

 private:
  int saved_;
};

// At most n threads for the OpenMP regions and teams started in this scope
// (the work around a minimisation follows the minimiser's team size: on a
// loaded machine each region of two threads waits milliseconds for a core).
class ThreadCap {
 public:
  explicit ThreadCap(int n) : saved_(omp_get_max_threads()) {
    if (n >= 1 && n < saved_) omp_set_num_threads(n);
  }
  ~ThreadCap() { omp_set_num_threads(saved_); }
  ThreadCap(const ThreadCap&) = delete;
  ThreadCap& operator=(const ThreadCap&) = delete;

 private:
  int saved_;
};

// Loop over [0, n) split across the team, each index once.
template <class Body>
void for_each_in_share(const Team& team, std::int64_t n, Body&& body) {
  const auto [begin, end] = team.share(n);
  for (std::int64_t i = begin; i < end; ++i) body(i);
}

}  // namespace granflow
