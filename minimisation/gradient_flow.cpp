// The force test is applied inside the right-hand side: the first point at
// which CVODE asks for F and the test holds is the result (a stage or a
// Jacobian-product probe is as good a minimum as a step end, and checking
// only step ends would cost one more evaluation per step). The right-hand
// side then reports an unrecoverable failure, which ends CVode() at once.
#include "gradient_flow.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

#include "evaluator.hpp"

namespace granflow::minimisation {

namespace {

enum class Stop { none, converged, budget, non_finite, error };

struct Run {
  Evaluator* eval = nullptr;
  std::span<double> stop_x;
  Stop stop = Stop::none;
  Evaluator::Point stop_point;
  std::exception_ptr error;  // thrown by the objective, rethrown once CVode has returned
  double stiffness = 1;
  double path_tolerance = 0;
  double residual = 0;  // the force residual at the last evaluation
};

// Error weights 1 / tolerance for every entry, asked for by CVODE at each
// step (settings.hpp): max(threshold, path_tolerance residual) / stiffness,
// so they follow the force as it falls and a relative test's scale. No
// relative part: positions are far from the origin, so an error relative
// to |x| would mean nothing.
int weights(N_Vector, N_Vector ewt, void* data) {
  const Run& r = *static_cast<const Run*>(data);
  const double t = std::max(r.eval->threshold(), r.path_tolerance * r.residual) / r.stiffness;
  if (!(t > 0)) return -1;
  N_VConst(1.0 / t, ewt);
  return 0;
}

int flow(N_Vector y, N_Vector ydot, Run& r);

// Exceptions must not unwind through CVODE's C frames.
int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  Run& r = *static_cast<Run*>(data);
  try {
    return flow(y, ydot, r);
  } catch (...) {
    r.error = std::current_exception();
    r.stop = Stop::error;
    return -1;
  }
}

int flow(N_Vector y, N_Vector ydot, Run& r) {
  if (r.stop != Stop::none) return -1;
  if (r.eval->must_stop()) {
    r.stop = Stop::budget;
    return -1;
  }
  const std::size_t n = std::size_t(N_VGetLength(y));
  const std::span<const double> x(N_VGetArrayPointer(y), n);
  const Evaluator::Point p = r.eval->evaluate(x, std::span<double>(N_VGetArrayPointer(ydot), n));
  r.residual = r.eval->residual(p);
  if (!p.finite || p.converged) {
    r.stop = p.finite ? Stop::converged : Stop::non_finite;
    r.stop_point = p;
    std::copy(x.begin(), x.end(), r.stop_x.begin());
    return -1;
  }
  return 0;
}

// CVODE reports the failures it returns; the status carries them here.
void quiet(int, const char*, const char*, char*, void*) {}

// Owners of the SUNDIALS objects, freed in reverse order of creation.
struct Sundials {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* cvode = nullptr;
  SUNLinearSolver linear = nullptr;
  ~Sundials() {
    if (cvode) CVodeFree(&cvode);
    if (linear) SUNLinSolFree(linear);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }
};

void require(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + call + " failed (flag " + std::to_string(flag) + ")");
}

template <class T>
T* require_ptr(T* p, const char* call) {
  if (!p) throw std::runtime_error(std::string("CVODE: ") + call + " failed");
  return p;
}

}  // namespace

MinimiserResult GradientFlow::minimise_on_this_team(Objective& objective, std::span<double> x,
                                                    const MinimiserSettings& settings) {
  detail::check_arguments(objective, x, settings);
  const GradientFlowSettings& g = settings.gradient_flow;
  const std::size_t n = x.size();
  stop_x_.assign(n, 0.0);
  Evaluator eval(objective, settings);
  Run run;
  run.eval = &eval;
  run.stop_x = stop_x_;
  run.stiffness = g.stiffness;
  run.path_tolerance = g.path_tolerance;

  // F at the start: the tolerance needs the threshold there (a relative
  // test's scale), and a state that already passes needs no integration.
  const Evaluator::Point start = eval.evaluate(x, stop_x_);
  if (!start.finite) return eval.result(Status::non_finite, 0, start);
  if (start.converged) return eval.result(Status::converged, 0, start);

  Sundials s;
  require(SUNContext_Create(nullptr, &s.context), "SUNContext_Create");
  // y wraps x: CVODE copies it at CVodeInit and writes each step's end back.
  s.y = require_ptr(N_VMake_Serial(sunindextype(n), x.data(), s.context), "N_VMake_Serial");
  s.cvode = require_ptr(CVodeCreate(CV_BDF, s.context), "CVodeCreate");
  require(CVodeSetErrHandlerFn(s.cvode, quiet, nullptr), "CVodeSetErrHandlerFn");
  require(CVodeInit(s.cvode, rhs, 0.0, s.y), "CVodeInit");
  require(CVodeSetUserData(s.cvode, &run), "CVodeSetUserData");
  // Matrix-free Newton: J v by CVODE's difference quotient of F.
  s.linear = require_ptr(SUNLinSol_SPGMR(s.y, SUN_PREC_NONE, g.krylov_dimension, s.context), "SUNLinSol_SPGMR");
  require(CVodeSetLinearSolver(s.cvode, s.linear, nullptr), "CVodeSetLinearSolver");
  require(CVodeWFtolerances(s.cvode, weights), "CVodeWFtolerances");

  // The first step, chosen here rather than by CVODE's estimator, whose
  // trial points lie far off the path (and where, on a landscape with open
  // contacts, the force test could hold): a first-order step errs by about
  // h^2 |H F| / 2 <= h^2 stiffness max|F_i| / 2, so keep that at the tolerance.
  run.residual = eval.residual(start);
  const double tolerance = std::max(eval.threshold(), g.path_tolerance * run.residual) / g.stiffness;
  require(CVodeSetInitStep(s.cvode, std::sqrt(2.0 * tolerance / (g.stiffness * start.norms.max_particle))),
          "CVodeSetInitStep");

  // With CV_ONE_STEP the output time only orients the integration and bounds
  // the first step; the flow runs until the force test stops it.
  constexpr sunrealtype kEndOfTime = 1e20;
  long steps = 0;
  int flag = 0;
  while (run.stop == Stop::none && flag >= 0) {
    if (steps >= settings.max_iterations) {
      run.stop = Stop::budget;
      break;
    }
    sunrealtype t = 0;
    flag = CVode(s.cvode, kEndOfTime, s.y, &t, CV_ONE_STEP);
    require(CVodeGetNumSteps(s.cvode, &steps), "CVodeGetNumSteps");
  }
  if (run.error) std::rethrow_exception(run.error);
  if (run.stop == Stop::converged || run.stop == Stop::non_finite) {
    std::copy(stop_x_.begin(), stop_x_.end(), x.begin());
    return eval.result(run.stop == Stop::converged ? Status::converged : Status::non_finite, steps, run.stop_point);
  }
  // Out of budget or a failed step: x holds the last step's end (CVODE
  // writes it to y); evaluate there so the objective's state matches x.
  const Evaluator::Point p = eval.evaluate(x, stop_x_);
  if (!p.finite) return eval.result(Status::non_finite, steps, p);
  if (p.converged) return eval.result(Status::converged, steps, p);
  return eval.result(run.stop == Stop::budget ? eval.out_of_budget() : Status::stalled, steps, p);
}

}  // namespace granflow::minimisation
