// Parameters of the minimisers: the common test and budgets, and one block
// per method (each minimiser reads only its own block).
#pragma once
#include <cstdint>

#include "convergence.hpp"

namespace granflow::minimisation {

// FIRE 2.0 (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)), unit
// mass. Times in code units (k_s = m = 1; the MD step is t_c / 50 = 0.045);
// the factors are the paper's Table 1. dt_max = 0.3 took the fewest force
// evaluations on 64-particle packings (2D phi 0.9, 3D phi 0.72, random and
// near-minimum starts): 0.2 and 0.5 took ~45% more, 0.8 three times more.
struct FireSettings {
  double dt_start = 0.1;
  double dt_max = 0.3;
  double dt_min = 0.002;  // dt is never cut below this (0.02 dt_start, as the paper)
  int n_delay = 20;       // steps after a restart before dt may grow
  int max_uphill = 2000;  // consecutive uphill steps (P <= 0) before giving up (stalled)
  double f_inc = 1.1;
  double f_dec = 0.5;
  double alpha_start = 0.25;
  double f_alpha = 0.99;
  bool initial_delay = true;  // no dt cut on uphill steps during the first n_delay steps
  double max_step = 0.1;      // max displacement of one particle per step (code length units)
};

// L-BFGS of NLopt (NLOPT_LD_LBFGS, Luksan's limited-memory variable metric).
struct LbfgsSettings {
  int memory = 10;  // stored correction pairs (nlopt_set_vector_storage)
};

// Gradient flow dx/dt = F by CVODE: BDF with a matrix-free Newton-Krylov
// corrector (SPGMR, no preconditioner). The local error per step is held
// below max(threshold, path_tolerance residual) / stiffness in length units:
// an error e in x changes F by up to lambda_max e, so with stiffness >=
// lambda_max (the largest Hessian eigenvalue) the integration error stays
// below path_tolerance times the current force (the path keeps that
// relative accuracy) and, at the end, below the force test's threshold.
struct GradientFlowSettings {
  double stiffness = 10;         // bound on lambda_max: 5.5 to 7 measured on 2D and 3D packings (k_s = 1)
  double path_tolerance = 1e-3;  // relative accuracy of the force along the path (0: threshold throughout)
  int krylov_dimension = 5;      // SPGMR subspace (CVODE's default)
};

struct MinimiserSettings {
  ConvergenceCriterion convergence;
  std::int64_t max_iterations = 100000;
  std::int64_t max_force_evaluations = 1000000;
  FireSettings fire;
  LbfgsSettings lbfgs;
  GradientFlowSettings gradient_flow;
  // Asked at every force evaluation, when set: true ends the minimisation
  // as if its budget ran out, with Status::interrupted (a driver's SIGINT).
  bool (*interrupt)() = nullptr;

  // Throws std::invalid_argument naming the first bad value.
  void validate() const;
};

}  // namespace granflow::minimisation
