#include "settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace granflow::minimisation {

namespace {

void require(bool ok, const char* what, double value) {
  if (!ok) throw std::invalid_argument(std::string(what) + ", got " + std::to_string(value));
}

}  // namespace

void MinimiserSettings::validate() const {
  convergence.validate();
  require(max_iterations > 0, "max_iterations must be positive", double(max_iterations));
  require(max_force_evaluations > 0, "max_force_evaluations must be positive", double(max_force_evaluations));

  const FireSettings& f = fire;
  require(f.dt_min > 0 && std::isfinite(f.dt_min), "fire.dt_min must be positive", f.dt_min);
  require(f.dt_start >= f.dt_min, "fire.dt_start must be at least fire.dt_min", f.dt_start);
  require(f.dt_max >= f.dt_start && std::isfinite(f.dt_max), "fire.dt_max must be finite and at least fire.dt_start",
          f.dt_max);
  require(f.n_delay >= 0, "fire.n_delay must not be negative", f.n_delay);
  require(f.max_uphill > 0, "fire.max_uphill must be positive", f.max_uphill);
  require(f.f_inc > 1, "fire.f_inc must exceed 1", f.f_inc);
  require(f.f_dec > 0 && f.f_dec < 1, "fire.f_dec must lie in (0, 1)", f.f_dec);
  require(f.alpha_start > 0 && f.alpha_start < 1, "fire.alpha_start must lie in (0, 1)", f.alpha_start);
  require(f.f_alpha > 0 && f.f_alpha <= 1, "fire.f_alpha must lie in (0, 1]", f.f_alpha);
  require(f.max_step > 0, "fire.max_step must be positive", f.max_step);

  require(lbfgs.memory >= 1, "lbfgs.memory must be at least 1", lbfgs.memory);

  const GradientFlowSettings& g = gradient_flow;
  require(g.stiffness > 0 && std::isfinite(g.stiffness), "gradient_flow.stiffness must be positive", g.stiffness);
  require(g.path_tolerance >= 0 && g.path_tolerance < 1, "gradient_flow.path_tolerance must lie in [0, 1)",
          g.path_tolerance);
  require(g.krylov_dimension >= 1, "gradient_flow.krylov_dimension must be at least 1", g.krylov_dimension);
}

}  // namespace granflow::minimisation
