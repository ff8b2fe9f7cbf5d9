// NLopt's L-BFGS (Luksan's code) has a gradient test of its own that cannot
// be switched off: it ends when max_k |dU/dx_k| <= 1e-8. granflow's test is
// stricter, so NLopt is handed s U with s chosen so that NLopt's test can
// only hold where granflow's already held (and stopped the run, see
// kNloptGradientTolerance). Its other tolerances (ftol, xtol, maxeval) are
// zero, i.e. off. When NLopt ends on its own anyway (a failed line search,
// round-off), it is restarted from its last iterate with a fresh memory as
// long as each run lowers the energy; otherwise the result is "stalled".
#include "lbfgs.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "evaluator.hpp"

namespace granflow::minimisation {

namespace {

// Luksan's fixed gradient tolerance in NLopt 2.7 (plis.c: tolg = 1e-8).
constexpr double kNloptGradientTolerance = 1e-8;

enum class Stop { none, converged, budget, non_finite, error };

// State shared with the C callback for one NLopt run.
struct Run {
  Evaluator* eval = nullptr;
  const MinimiserSettings* settings = nullptr;
  nlopt_opt opt = nullptr;
  std::span<double> force;
  std::span<double> stop_x;          // where the run was stopped
  double scale = 1;                  // s of U handed to NLopt, fixed at the run's first call
  double best_energy = 0;            // lowest U seen in this and earlier runs
  std::int64_t* descents = nullptr;  // evaluations that lowered best_energy (the iteration count)
  Stop stop = Stop::none;
  Evaluator::Point stop_point;
  std::exception_ptr error;  // thrown by the objective, rethrown once NLopt has returned
  bool first = true;
};

double evaluate_for_nlopt(unsigned n, const double* x, double* grad, Run& r);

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

double evaluate_for_nlopt(unsigned n, const double* x, double* grad, Run& r) {
  // After a stop request Luksan finishes its line search before it looks at
  // the flag: answer without evaluating (zero gradient ends it quickly).
  if (r.stop != Stop::none) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return r.stop == Stop::converged || r.stop == Stop::budget ? r.scale * r.stop_point.energy : HUGE_VAL;
  }
  const std::span<const double> xs(x, n);
  auto halt = [&](Stop why, const Evaluator::Point& p) {
    r.stop = why;
    r.stop_point = p;
    std::copy(xs.begin(), xs.end(), r.stop_x.begin());
    nlopt_force_stop(r.opt);
    if (grad) std::fill(grad, grad + n, 0.0);
    return why == Stop::non_finite ? HUGE_VAL : r.scale * p.energy;
  };
  const Evaluator::Point p = r.eval->evaluate(xs, r.force);
  if (r.first) {
    r.first = false;
    // With this s, NLopt's max_k s|dU/dx_k| <= 1e-8 implies |F|_2 <= threshold / 2.
    const double threshold = r.eval->threshold();
    r.scale = p.finite && threshold > 0 ? 2.0 * kNloptGradientTolerance * std::sqrt(double(n)) / threshold : 1.0;
  }
  if (!p.finite) return halt(Stop::non_finite, p);
  if (p.energy < r.best_energy) {
    r.best_energy = p.energy;
    ++*r.descents;
  }
  if (p.converged) return halt(Stop::converged, p);
  if (*r.descents >= r.settings->max_iterations || r.eval->budget_exhausted()) return halt(Stop::budget, p);
  if (grad)
    for (unsigned k = 0; k < n; ++k) grad[k] = -r.scale * r.force[k];
  return r.scale * p.energy;
}

struct NloptHandle {
  nlopt_opt opt;
  ~NloptHandle() { nlopt_destroy(opt); }
};

void require(nlopt_result r, const char* call) {
  if (r < 0) throw std::runtime_error(std::string("NLopt: ") + call + " failed (" + nlopt_result_to_string(r) + ")");
}

}  // namespace

MinimiserResult Lbfgs::minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) {
  detail::check_arguments(objective, x, settings);
  const std::size_t n = x.size();
  if (n > std::numeric_limits<unsigned>::max()) throw std::invalid_argument("lbfgs: too many coordinates for NLopt");
  force_.assign(n, 0.0);
  stop_x_.assign(n, 0.0);
  Evaluator eval(objective, settings);
  std::int64_t descents = 0;
  double best_energy = std::numeric_limits<double>::infinity();

  for (;;) {
    NloptHandle h{nlopt_create(NLOPT_LD_LBFGS, unsigned(n))};
    if (!h.opt) throw std::runtime_error("NLopt: nlopt_create failed");
    Run run;
    run.eval = &eval;
    run.settings = &settings;
    run.opt = h.opt;
    run.force = force_;
    run.stop_x = stop_x_;
    run.best_energy = best_energy;
    run.descents = &descents;
    const double energy_before = best_energy;
    require(nlopt_set_min_objective(h.opt, callback, &run), "nlopt_set_min_objective");
    require(nlopt_set_vector_storage(h.opt, unsigned(settings.lbfgs.memory)), "nlopt_set_vector_storage");
    require(nlopt_set_ftol_rel(h.opt, 0), "nlopt_set_ftol_rel");
    require(nlopt_set_ftol_abs(h.opt, 0), "nlopt_set_ftol_abs");
    require(nlopt_set_xtol_rel(h.opt, 0), "nlopt_set_xtol_rel");
    require(nlopt_set_maxeval(h.opt, 0), "nlopt_set_maxeval");
    double minf = 0;
    const nlopt_result outcome = nlopt_optimize(h.opt, x.data(), &minf);
    if (outcome == NLOPT_INVALID_ARGS || outcome == NLOPT_OUT_OF_MEMORY)
      throw std::runtime_error(std::string("NLopt L-BFGS: ") + nlopt_result_to_string(outcome));
    if (run.error) std::rethrow_exception(run.error);
    best_energy = run.best_energy;

    if (run.stop != Stop::none) {
      std::copy(stop_x_.begin(), stop_x_.end(), x.begin());  // the last point evaluated
      const Status s = run.stop == Stop::converged ? Status::converged
                       : run.stop == Stop::budget  ? Status::max_iterations
                                                   : Status::non_finite;
      return eval.result(s, descents, run.stop_point);
    }
    // NLopt ended by itself, x is its last iterate: go on while runs make progress.
    if (!(best_energy < energy_before) || eval.budget_exhausted()) {
      const Evaluator::Point p = eval.evaluate(x, force_);  // the contract: the last evaluation is at x
      if (!p.finite) return eval.result(Status::non_finite, descents, p);
      return eval.result(p.converged ? Status::converged : Status::stalled, descents, p);
    }
  }
}

}  // namespace granflow::minimisation
