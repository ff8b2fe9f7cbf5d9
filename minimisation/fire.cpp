#include "fire.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "evaluator.hpp"
#include "reduce.hpp"

namespace granflow::minimisation {

namespace {

// What a step needs of the state just evaluated, from one pass over it.
struct StepSums {
  double f2 = 0, fmax2 = 0, fv = 0, v2 = 0;  // |F|^2, max_i |F_i|^2, F.v, |v|^2
};

// One block of step_sums. Plain restrict pointers and a compile-time d
// (0: d at run time) so the compiler keeps the scalars in registers.
template <int kD>
std::array<double, 4> step_sums_block(const double* __restrict f, const double* __restrict v, std::size_t begin,
                                      std::size_t end, int d_run) {
  const int d = kD > 0 ? kD : d_run;
  double f2 = 0, fmax2 = 0, fv = 0, v2 = 0;
  for (std::size_t i = begin; i < end; i += std::size_t(d)) {
    double p2 = 0;
    for (int k = 0; k < d; ++k) {
      p2 += f[i + k] * f[i + k];
      fv += f[i + k] * v[i + k];
      v2 += v[i + k] * v[i + k];
    }
    f2 += p2;
    fmax2 = std::max(fmax2, p2);
  }
  return {f2, fmax2, fv, v2};
}

// Work arrays of the team's reductions, sized before the team starts; one
// each, so a pass's fold never races the next pass's writes.
struct ReduceBuffers {
  explicit ReduceBuffers(std::size_t n) : sums(block_count(n)), update(block_count(n)) {}
  std::vector<std::array<double, 4>> sums;
  std::vector<std::array<double, 2>> update;
};

StepSums step_sums(const Team& team, ReduceBuffers& buffers, const Objective::Arrays& a, int d) {
  const double* f = a.f.data();
  const double* v = a.v.data();
  const auto r = blocked_reduce<4>(
      team, buffers.sums, a.f.size(),
      [&](std::size_t begin, std::size_t end) {
        return d == 3   ? step_sums_block<3>(f, v, begin, end, d)
               : d == 2 ? step_sums_block<2>(f, v, begin, end, d)
                        : step_sums_block<0>(f, v, begin, end, d);
      },
      [](std::array<double, 4>& t, const std::array<double, 4>& q) {
        t[0] += q[0];
        t[1] = std::max(t[1], q[1]);
        t[2] += q[2];
        t[3] += q[3];
      });
  return {r[0], r[1], r[2], r[3]};
}

// The coefficients of one FIRE step's update pass.
struct StepCoefficients {
  double dt, keep, towards_f, kept_v, back;
};

// One block of the update pass: w = keep (kept_v v + dt f) + towards_f f,
// x += dt w - back v, v = w. Returns max_i |w_i|^2 and max_i |v_i|^2 (old v).
// In chunks: first the entry-wise update with the squares set aside (a
// loop the compiler vectorises), then each particle's sums of squares in
// the same order as entry by entry, so the bits are those of one loop.
template <int kD>
std::array<double, 2> update_block(double* __restrict x, double* __restrict v, const double* __restrict f,
                                   StepCoefficients c, std::size_t begin, std::size_t end, int d_run) {
  const int d = kD > 0 ? kD : d_run;
  constexpr std::size_t kChunk = 96;  // entries; a multiple of 2 and 3
  double w2max = 0, back2max = 0;
  double w2[kChunk], b2[kChunk];
  const std::size_t chunk = kChunk / std::size_t(d) * std::size_t(d);  // whole particles
  for (std::size_t c0 = begin; c0 < end; c0 += chunk) {
    const std::size_t m = std::min(chunk, end - c0);
    double* __restrict xc = x + c0;
    double* __restrict vc = v + c0;
    const double* __restrict fc = f + c0;
    for (std::size_t j = 0; j < m; ++j) {
      const double vo = vc[j], fo = fc[j];
      const double w = c.keep * (c.kept_v * vo + c.dt * fo) + c.towards_f * fo;
      xc[j] += c.dt * w - c.back * vo;
      vc[j] = w;
      w2[j] = w * w;
      b2[j] = vo * vo;
    }
    for (std::size_t j = 0; j < m; j += std::size_t(d)) {
      double pw = 0, pb = 0;
      for (int k = 0; k < d; ++k) {
        pw += w2[j + std::size_t(k)];
        pb += b2[j + std::size_t(k)];
      }
      w2max = std::max(w2max, pw);
      back2max = std::max(back2max, pb);
    }
  }
  return {w2max, back2max};
}

// The update pass; each block's new positions go to the objective's copy
// (moved_entries) while they are in cache.
template <class State>
std::array<double, 2> update(const Team& team, ReduceBuffers& buffers, const Objective::Arrays& a,
                             const StepCoefficients& c, int d, State& state) {
  double* x = a.x.data();
  double* v = a.v.data();
  const double* f = a.f.data();
  return blocked_reduce<2>(
      team, buffers.update, a.x.size(),
      [&](std::size_t begin, std::size_t end) {
        const auto m = d == 3   ? update_block<3>(x, v, f, c, begin, end, d)
                       : d == 2 ? update_block<2>(x, v, f, c, begin, end, d)
                                : update_block<0>(x, v, f, c, begin, end, d);
        state.moved_entries(begin, end);
        return m;
      },
      [](std::array<double, 2>& t, const std::array<double, 2>& q) {
        t[0] = std::max(t[0], q[0]);
        t[1] = std::max(t[1], q[1]);
      });
}

ForceNorms norms_of(const StepSums& s) {
  ForceNorms n;
  n.finite = std::isfinite(s.f2);  // NaN and inf propagate into the sum of squares
  n.two_norm = std::sqrt(s.f2);
  n.max_particle = std::sqrt(s.fmax2);
  return n;
}

// The minimiser's own x with FIRE's v and f (any objective), on one thread:
// the objective's evaluate() parallelises itself.
class OwnArrays {
 public:
  OwnArrays(Objective& o, std::span<double> x, std::vector<double>& f, std::vector<double>& v) : o_(o), x_(x) {
    f.assign(x.size(), 0.0);
    v.assign(x.size(), 0.0);
    a_ = {x, v, f};
  }
  template <class Body>
  void run(Body&& body, int) {
    body(Team::alone());
  }
  Objective::Arrays arrays() const { return a_; }
  double evaluate(const Team&, double, bool) { return o_.evaluate(x_, a_.f); }
  void moved_entries(std::size_t, std::size_t) {}
  bool energy_computed() const { return true; }
  double energy() const { return std::numeric_limits<double>::quiet_NaN(); }  // never asked
  void finish() {}

 private:
  Objective& o_;
  std::span<double> x_;
  Objective::Arrays a_;
};

// The objective's arrays, stepped in place by a team of threads that runs
// the whole minimisation (one parallel region, spinning barriers between
// passes); the energy only where asked.
class LentArrays {
 public:
  LentArrays(Objective& o, std::span<double> x, bool with_energy) : o_(o), x_(x), with_energy_(with_energy) {
    o_.load_arrays(x);
  }
  template <class Body>
  void run(Body&& body, int team_size) {
    run_team(body, team_size);
  }
  Objective::Arrays arrays() { return o_.arrays(); }
  double evaluate(const Team& team, double moved, bool packed) {
    return o_.evaluate_arrays(team, moved, with_energy_, packed);
  }
  void moved_entries(std::size_t begin, std::size_t end) { o_.moved_entries(begin, end); }
  bool energy_computed() const { return with_energy_; }
  double energy() { return o_.energy_of_arrays(); }
  void finish() { o_.store_arrays(x_); }

 private:
  Objective& o_;
  std::span<double> x_;
  bool with_energy_;
};

// How one thread's run of the FIRE loop ended (the same on every thread);
// suspended: at the team's probe, to go on alone (status unset).
struct Outcome {
  Status status = Status::converged;
  std::int64_t iterations = 0;
  Evaluator::Point point;
  bool suspended = false;
};

// The FIRE loop's variables between two steps: what a run that goes on
// from a suspended one needs (the arrays hold x, v and f of `point`).
struct LoopState {
  bool started = false;
  std::int64_t step = 1;  // the next step
  double dt = 0, alpha = 0;
  int downhill = 0, uphill = 0;  // consecutive steps with P > 0 and with P <= 0
  StepSums s;
  Evaluator::Point point;
};

// The answer of settings.interrupt, asked by the team's leader at step k
// into slot k % 2 and read by all at step k + 1: the step's passes end in
// barriers, so every thread reads the same answer, and the next write to a
// slot comes after all have read it.
using InterruptSlots = std::array<std::atomic<bool>, 2>;

// A team on trial: at step kProbeStep its leader compares the time taken
// with what one thread would have taken (beat, seconds per evaluation) and
// all threads read the verdict after a barrier. One step of a team that
// lost its cores costs a few ms (a 2-core VM at load 10 ran 10x slower than
// one thread), so it is not kept for a whole minimisation.
struct Probe {
  static constexpr std::int64_t kProbeStep = 48;
  double beat = 0;  // 0: no trial; < 0: a trial always lost (tests)
  std::chrono::steady_clock::time_point start;
  std::atomic<bool> lost{false};
};

// The FIRE loop as run by one thread of `team`: every thread takes the
// same decisions from the same folded sums, and works on its share of the
// arrays. eval is this thread's own bookkeeping, st its loop variables
// (from a suspended run, or fresh).
template <class State>
Outcome fire_loop(const Team& team, Objective& objective, State& state, const MinimiserSettings& settings,
                  Evaluator& eval, ReduceBuffers& buffers, InterruptSlots& interrupt, LoopState& st, Probe& probe) {
  const FireSettings& p = settings.fire;
  const int d = objective.dimension();
  const double max_step = std::min(p.max_step, objective.max_step_hint());
  auto finish = [&](Status status, std::int64_t iterations) { return Outcome{status, iterations, st.point}; };

  Objective::Arrays a = state.arrays();
  if (!st.started) {
    st.started = true;
    const double energy = state.evaluate(team, std::numeric_limits<double>::infinity(), false);
    a = state.arrays();
    st.s = step_sums(team, buffers, a, d);
    st.point = eval.judge(energy, norms_of(st.s), state.energy_computed());
    if (!st.point.finite) return finish(Status::non_finite, 0);
    if (st.point.converged) return finish(Status::converged, 0);
    st.dt = p.dt_start;
    st.alpha = p.alpha_start;
  }
  // In registers for the loop; back into st only on suspension.
  double dt = st.dt, alpha = st.alpha;
  int downhill = st.downhill, uphill = st.uphill;
  StepSums s = st.s;
  for (std::int64_t step = st.step;; ++step) {
    if (step > settings.max_iterations || eval.budget_exhausted()) return finish(Status::max_iterations, step - 1);
    if (step == Probe::kProbeStep && probe.beat != 0 && team.size() > 1) {
      if (team.leader()) {
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - probe.start).count();
        probe.lost.store(probe.beat < 0 || seconds > probe.beat * double(eval.evaluations()),
                         std::memory_order_relaxed);
      }
      team.barrier();
      if (probe.lost.load(std::memory_order_relaxed)) {
        st = {true, step, dt, alpha, downhill, uphill, s, st.point};
        Outcome o = finish(Status::converged, step - 1);
        o.suspended = true;
        return o;
      }
    }
    if (step > 1 && interrupt[(step - 1) & 1].load(std::memory_order_relaxed))
      return finish(Status::interrupted, step - 1);
    if (team.leader() && settings.interrupt) interrupt[step & 1].store(settings.interrupt(), std::memory_order_relaxed);

    // Power P = F . v decides between speeding up and restarting.
    const bool downhill_step = s.fv > 0;
    if (downhill_step) {
      uphill = 0;
      if (++downhill > p.n_delay) {
        dt = std::min(dt * p.f_inc, p.dt_max);
        alpha *= p.f_alpha;
      }
    } else {
      downhill = 0;
      if (++uphill > p.max_uphill) return finish(Status::stalled, step - 1);
      // Early uphill steps (from v = 0 at the start) must not shrink dt.
      if (!(p.initial_delay && step < p.n_delay)) {
        if (dt * p.f_dec >= p.dt_min) dt *= p.f_dec;
        alpha = p.alpha_start;
      }
    }

    // Semi-implicit Euler in one pass: the kick v' = v + dt F (uphill: the
    // half step back x -= dt v / 2, then v' = dt F from rest), the mixing
    // v = (1 - alpha) v' + alpha |v'| F / |F|, the drift x += dt v. |v'|^2
    // follows from the sums of the last pass, so no pass is spent on it.
    const double v2_kicked = downhill_step ? std::max(0.0, s.v2 + 2.0 * dt * s.fv + dt * dt * s.f2) : dt * dt * s.f2;
    const double keep = 1.0 - alpha, towards_f = s.f2 > 0 ? alpha * std::sqrt(v2_kicked / s.f2) : 0.0;
    const double back = downhill_step ? 0.0 : 0.5 * dt, kept_v = downhill_step ? 1.0 : 0.0;
    const auto m = update(team, buffers, a, {dt, keep, towards_f, kept_v, back}, d, state);
    // Cap the largest particle displacement by slowing all particles down:
    // x then moves by exactly dt v, and the cap can only remove kinetic
    // energy. (Shortening the step instead, with v kept, lets v grow while x
    // lags behind, and the run escapes along the soft directions.) Rare
    // once a run has settled, so it is a second pass taking back the excess.
    const double vmax = std::sqrt(m[0]);
    double drift = dt * vmax;
    if (drift > max_step) {
      // In the update's blocks, each passed to the objective again, then a
      // barrier: evaluate() is told all moves are packed and done.
      const double slow = max_step / drift, excess = dt * (1.0 - slow);
      const auto [first, last] = team.share(std::int64_t(block_count(a.x.size())));
      for (std::int64_t b = first; b < last; ++b) {
        const std::size_t begin = std::size_t(b) * detail::kBlock, end = std::min(a.x.size(), begin + detail::kBlock);
        for (std::size_t i = begin; i < end; ++i) {
          a.x[i] -= excess * a.v[i];
          a.v[i] *= slow;
        }
        state.moved_entries(begin, end);
      }
      team.barrier();
      drift = max_step;
    }
    const double moved = drift + back * std::sqrt(m[1]);  // per particle |dt v - back v_old| <= this

    const double energy = state.evaluate(team, moved, true);
    a = state.arrays();
    s = step_sums(team, buffers, a, d);
    st.point = eval.judge(energy, norms_of(s), state.energy_computed());
    if (!st.point.finite) return finish(Status::non_finite, step);
    if (st.point.converged) return finish(Status::converged, step);
  }
}

// How the team of a run did, for TeamSizeChoice.
struct TeamRun {
  int size = 1;
  double beat = 0;               // seconds per evaluation of one thread, to be beaten (Probe::beat)
  double seconds = 0;            // on `size` threads
  std::int64_t evaluations = 0;  // on `size` threads
  bool lost = false;             // the trial was lost and the run went on alone
};

template <class State>
MinimiserResult run_fire(Objective& objective, State& state, const MinimiserSettings& settings, TeamRun& run) {
  ReduceBuffers buffers(objective.size());
  Outcome outcome;
  std::optional<Evaluator> leader;
  LoopState loop;
  InterruptSlots interrupt{};
  Probe probe;
  probe.beat = run.beat;
  probe.start = std::chrono::steady_clock::now();
  const auto body = [&](const Team& team) {
    Evaluator eval = leader ? *leader : Evaluator(objective, settings);
    LoopState st = loop;
    const Outcome o = fire_loop(team, objective, state, settings, eval, buffers, interrupt, st, probe);
    team.barrier();  // all have read `loop` and `leader`
    if (team.leader()) {
      outcome = o;
      leader.emplace(eval);
      loop = st;
    }
  };
  state.run(body, run.size);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - probe.start).count();
  run.evaluations = leader->evaluations();
  if (outcome.suspended) {  // on alone, from where the team stopped: the same steps
    run.lost = true;
    state.run(body, 1);
  }
  if (!state.energy_computed() && outcome.point.finite) {
    const ThreadCap cap(run.lost ? 1 : run.size);
    outcome.point.energy = state.energy();
  }
  state.finish();
  return leader->result(outcome.status, outcome.iterations, outcome.point);
}

}  // namespace

MinimiserResult Fire::minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) {
  detail::check_arguments(objective, x, settings);
  if (objective.has_arrays()) {
    // The energy is needed at every evaluation only for the relative test's force scale.
    LentArrays state(objective, x, settings.convergence.kind == ToleranceKind::relative);
    const int full = full_team_size();
    TeamRun run;
    run.size = policy_ == TeamPolicy::chosen ? team_size_.next(full) : full;
    if (policy_ == TeamPolicy::chosen && run.size > 1) run.beat = team_size_.rate(false);
    if (policy_ == TeamPolicy::full_then_alone) run.beat = -1;
    const auto start = std::chrono::steady_clock::now();
    const MinimiserResult r = run_fire(objective, state, settings, run);
    // Not counted, or one thread would be chosen on the start-up of a
    // team on an already minimised state.
    if (r.force_evaluations < TeamSizeChoice::kFewestTimed) return r;
    if (run.lost) {
      team_size_.record(run.size, run.seconds, double(run.evaluations));
      team_size_.record(1,
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - run.seconds,
                        double(r.force_evaluations - run.evaluations));
    } else {
      team_size_.record(run.size, run.seconds, double(r.force_evaluations));
    }
    return r;
  }
  OwnArrays state(objective, x, force_, velocity_);
  TeamRun run;
  return run_fire(objective, state, settings, run);
}

}  // namespace granflow::minimisation
