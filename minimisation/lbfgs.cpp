// Three things stand between NLopt's L-BFGS (Luksan's code) and granflow's
// force test:
// - a gradient test of its own that cannot be switched off (it ends when
//   max_k |dU/dx_k| <= 1e-8). NLopt is handed s U with s chosen so that its
//   test can only hold where granflow's already held and stopped the run
//   (kNloptGradientTolerance). Its other tolerances are zero, i.e. off.
// - round-off in U. Near a minimum a step lowers U by about |F|^2 / lambda,
//   which falls below the round-off of U itself (~1e-16 U) at |F| ~ 1e-9 for
//   a packing, long before |F| ~ 1e-11; the energy-based line search then
//   fails. Once NLopt has ended on its own, it is restarted from its last
//   iterate x_r and handed the energy change from there by the trapezoidal
//   rule, dU = -(F(x_r) + F(x)) . (x - x_r) / 2: exact for a quadratic U
//   (U is quadratic between contact changes) and computed from forces and a
//   small displacement, so accurate to round-off of dU, not of U.
// - NLopt's own ends (failed line search, its ftol on equal energies) and
//   runs that stop descending: the next run starts from the lowest point of
//   the last, as long as each trapezoidal run halves the residual;
//   otherwise the result is "stalled".
#include "lbfgs.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "evaluator.hpp"
#include "reduce.hpp"

namespace granflow::minimisation {

namespace {

// Luksan's fixed gradient tolerance in NLopt 2.7 (plis.c: tolg = 1e-8).
constexpr double kNloptGradientTolerance = 1e-8;
// A restart must lower the best residual at least by this factor to count as progress.
constexpr double kProgress = 0.5;
// A run that has not lowered its value in this many evaluations is ended
// (Luksan's restarts can cycle on a force that is not the gradient of U),
// and so is a trapezoidal run that has not lowered the residual, its aim.
constexpr int kEvaluationsWithoutDescent = 200;

// no_progress ends a run like NLopt ending by itself; the others end minimise().
enum class Stop { none, no_progress, converged, budget, non_finite, error };

// State shared with the C callback for one NLopt run.
struct Run {
  Evaluator* eval = nullptr;
  const MinimiserSettings* settings = nullptr;
  nlopt_opt opt = nullptr;
  std::span<double> force;
  std::span<double> stop_x;          // where the run was stopped
  std::span<double> best_x;          // where the run's value was lowest
  double d = 1;                      // particle dimension
  bool trapezoidal = false;          // hand NLopt dU from the run's first point, not U
  std::span<double> ref_x, ref_f;    // the first point of a trapezoidal run and its force
  double scale = 1;                  // s of the energy handed to NLopt, fixed at the run's first call
  double best_value = 0;             // lowest unscaled value handed to NLopt in this run
  double best_residual = 0;          // lowest residual seen in this and earlier runs
  std::int64_t* descents = nullptr;  // evaluations that lowered best_value (the iteration count)
  int since_descent = 0;
  int since_residual_drop = 0;
  Stop stop = Stop::none;
  Evaluator::Point stop_point;
  double stop_value = 0;
  std::exception_ptr error;  // thrown by the objective, rethrown once NLopt has returned
  bool first = true;
};

// -(F(x_r) + F(x)) . (x - x_r) / 2, summed block by block (thread-count invariant).
double trapezoidal_change(const Run& r, const double* x) {
  return -0.5 * blocked_sums<1>(r.force.size(), [&](std::size_t begin, std::size_t end) {
    return std::array<double, 1>{
        lane_sum(begin, end, [&](std::size_t k) { return (r.ref_f[k] + r.force[k]) * (x[k] - r.ref_x[k]); })};
  })[0];
}

double evaluate_for_nlopt(unsigned n, const double* x, double* grad, Run& r) {
  // After a stop request Luksan finishes its line search before it looks at
  // the flag: answer without evaluating (a zero gradient ends it quickly).
  if (r.stop != Stop::none) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return r.stop == Stop::converged || r.stop == Stop::budget || r.stop == Stop::no_progress ? r.scale * r.stop_value
                                                                                              : HUGE_VAL;
  }
  const std::span<const double> xs(x, n);
  const Evaluator::Point p = r.eval->evaluate(xs, r.force);
  if (r.first && p.finite) {
    // NLopt's max_k s|F_k| <= 1e-8 implies |F_i| <= sqrt(d) 1e-8 / s and
    // |F|_2 <= sqrt(N d) 1e-8 / s: with this s, at most threshold / 2. (A
    // far larger s would do too, but Luksan's line search breaks down when
    // s |F| gets huge.)
    const double threshold = r.eval->threshold();
    const double entries = r.settings->convergence.measure == ForceMeasure::max_particle ? r.d : double(n);
    if (threshold > 0) r.scale = 2.0 * kNloptGradientTolerance * std::sqrt(entries) / threshold;
    if (r.trapezoidal) {
      std::copy(xs.begin(), xs.end(), r.ref_x.begin());
      std::copy(r.force.begin(), r.force.end(), r.ref_f.begin());
    }
  }
  const double value = !p.finite ? HUGE_VAL : r.trapezoidal ? (r.first ? 0.0 : trapezoidal_change(r, x)) : p.energy;
  auto halt = [&](Stop why) {
    r.stop = why;
    r.stop_point = p;
    r.stop_value = value;
    std::copy(xs.begin(), xs.end(), r.stop_x.begin());
    nlopt_force_stop(r.opt);
    if (grad) std::fill(grad, grad + n, 0.0);
    return why == Stop::non_finite ? HUGE_VAL : r.scale * value;
  };
  if (!p.finite) return halt(Stop::non_finite);
  // A run's first point is its start (or the last run's iterate), no descent.
  if (r.first || value < r.best_value) {
    if (!r.first) ++*r.descents;
    r.best_value = value;
    r.since_descent = 0;
    std::copy(xs.begin(), xs.end(), r.best_x.begin());
  } else {
    ++r.since_descent;
  }
  r.first = false;
  const double residual = r.eval->residual(p);
  if (residual < r.best_residual) {
    r.best_residual = residual;
    r.since_residual_drop = 0;
  } else {
    ++r.since_residual_drop;
  }
  if (p.converged) return halt(Stop::converged);
  if (*r.descents >= r.settings->max_iterations || r.eval->must_stop()) return halt(Stop::budget);
  if (r.since_descent >= kEvaluationsWithoutDescent ||
      (r.trapezoidal && r.since_residual_drop >= kEvaluationsWithoutDescent))
    return halt(Stop::no_progress);
  if (grad)
    for (unsigned k = 0; k < n; ++k) grad[k] = -r.scale * r.force[k];
  return r.scale * value;
}

// Exceptions must not unwind through NLopt's C frames.
double callback(unsigned n, const double* x, double* grad, void* data) {
  Run& r = *static_cast<Run*>(data);
  try {
    return evaluate_for_nlopt(n, x, grad, r);
  } catch (...) {
    r.error = std::current_exception();
    r.stop = Stop::error;
    nlopt_force_stop(r.opt);
    if (grad) std::fill(grad, grad + n, 0.0);
    return HUGE_VAL;
  }
}

struct NloptHandle {
  nlopt_opt opt;
  ~NloptHandle() { nlopt_destroy(opt); }
};

void require(nlopt_result r, const char* call) {
  if (r < 0) throw std::runtime_error(std::string("NLopt: ") + call + " failed (" + nlopt_result_to_string(r) + ")");
}

}  // namespace

MinimiserResult Lbfgs::minimise_on_this_team(Objective& objective, std::span<double> x,
                                             const MinimiserSettings& settings) {
  detail::check_arguments(objective, x, settings);
  const std::size_t n = x.size();
  if (n > std::numeric_limits<unsigned>::max()) throw std::invalid_argument("lbfgs: too many coordinates for NLopt");
  force_.assign(n, 0.0);
  stop_x_.assign(n, 0.0);
  best_x_.assign(x.begin(), x.end());
  Evaluator eval(objective, settings);
  std::int64_t descents = 0;
  double best_residual = std::numeric_limits<double>::infinity();

  for (int run_index = 0;; ++run_index) {
    NloptHandle h{nlopt_create(NLOPT_LD_LBFGS, unsigned(n))};
    if (!h.opt) throw std::runtime_error("NLopt: nlopt_create failed");
    Run run;
    run.eval = &eval;
    run.settings = &settings;
    run.opt = h.opt;
    run.force = force_;
    run.stop_x = stop_x_;
    run.best_x = best_x_;
    run.d = objective.dimension();
    run.trapezoidal = run_index > 0;
    if (run.trapezoidal) {
      ref_x_.resize(n);
      ref_f_.resize(n);
      run.ref_x = ref_x_;
      run.ref_f = ref_f_;
    }
    run.best_residual = best_residual;
    run.descents = &descents;
    const double residual_before = best_residual;
    require(nlopt_set_min_objective(h.opt, callback, &run), "nlopt_set_min_objective");
    require(nlopt_set_vector_storage(h.opt, unsigned(settings.lbfgs.memory)), "nlopt_set_vector_storage");
    require(nlopt_set_ftol_rel(h.opt, 0), "nlopt_set_ftol_rel");
    require(nlopt_set_ftol_abs(h.opt, 0), "nlopt_set_ftol_abs");
    require(nlopt_set_xtol_rel(h.opt, 0), "nlopt_set_xtol_rel");
    require(nlopt_set_maxeval(h.opt, 0), "nlopt_set_maxeval");
    double minf = 0;
    const nlopt_result outcome = nlopt_optimize(h.opt, x.data(), &minf);
    if (run.error) std::rethrow_exception(run.error);
    if (outcome == NLOPT_INVALID_ARGS || outcome == NLOPT_OUT_OF_MEMORY)
      throw std::runtime_error(std::string("NLopt L-BFGS: ") + nlopt_result_to_string(outcome));
    best_residual = run.best_residual;

    if (run.stop != Stop::none && run.stop != Stop::no_progress) {
      std::copy(stop_x_.begin(), stop_x_.end(), x.begin());  // the last point evaluated
      const Status s = run.stop == Stop::converged ? Status::converged
                       : run.stop == Stop::budget  ? eval.out_of_budget()
                                                   : Status::non_finite;
      return eval.result(s, descents, run.stop_point);
    }
    // NLopt ended by itself (or the run made no progress): go on from the
    // run's lowest point, which NLopt's x need not be after a failed search.
    std::copy(best_x_.begin(), best_x_.end(), x.begin());
    const bool progress = run_index == 0 || best_residual < kProgress * residual_before;
    if (!progress || eval.budget_exhausted()) {
      const Evaluator::Point p = eval.evaluate(x, force_);  // the contract: the last evaluation is at x
      if (!p.finite) return eval.result(Status::non_finite, descents, p);
      if (!p.converged && eval.interrupted()) return eval.result(Status::interrupted, descents, p);
      return eval.result(p.converged ? Status::converged : Status::stalled, descents, p);
    }
  }
}

}  // namespace granflow::minimisation
