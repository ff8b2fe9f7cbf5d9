// The frictionless linear spring-dashpot contact law (SCIENCE.md section 2)
// as a small evaluator: parameters in a plain struct, one pair in, force out.
#pragma once
#include <cmath>

namespace granflow {

struct SpringDashpot {
  double stiffness = 1.0;  // k_s
  double damping = 0.0;    // eta

  // eta for restitution e of a binary collision of two particles of mass m
  // (reduced mass m/2): e = exp(-pi / sqrt(2 m k / eta^2 - 1)).
  static SpringDashpot from_restitution(double k, double e, double mass = 1.0) {
    SpringDashpot c;
    c.stiffness = k;
    if (e >= 1.0) { c.damping = 0.0; return c; }
    const double q = M_PI / std::log(1.0 / e);
    c.damping = std::sqrt(2.0 * mass * k / (1.0 + q * q));
    return c;
  }

  // Binary collision time t_c = pi / sqrt(2 k/m - (eta/m)^2).
  double collision_time(double mass = 1.0) const {
    return M_PI / std::sqrt(2.0 * stiffness / mass - (damping / mass) * (damping / mass));
  }

  // Time unit t0 = eta / k_s (for e = 1 there is no damping: use t_c).
  double time_unit() const { return damping > 0 ? damping / stiffness : collision_time(); }

  // Normal force magnitude along n_ij (positive = repulsive) for overlap
  // zeta > 0 and normal relative velocity vn = v_ij . n_ij.
  double elastic(double zeta) const { return stiffness * zeta; }
  double dashpot(double vn) const { return -damping * vn; }
  double energy(double zeta) const { return 0.5 * stiffness * zeta * zeta; }
};

}  // namespace granflow
