// The contact laws (docs/physics.md section 2) as small evaluators: parameters in
// a plain struct, one pair's geometry in, force and energy out. Every place
// that evaluates a contact (the scalar and the SIMD pair kernels, the
// observables, the minimisers' energy) calls these, so the law is written
// once. T is double or a SIMD lane type with the same operators.
#pragma once
#include <cmath>

namespace granflow {

// The separation r_ij = r_i - r_j of a stored pair and what the laws need.
template <class T>
struct PairGeometry {
  T dx, dy, dz;  // r_ij (dz = 0 in 2D)
  T r, inv_r;
  T zeta;        // overlap R_i + R_j - r; a contact when > 0
};

template <class T>
[[gnu::always_inline]] inline PairGeometry<T> pair_geometry(T dx, T dy, T dz, T contact_distance) {
  using std::sqrt;
  const T r = sqrt(dx * dx + dy * dy + dz * dz);
  const T inv_r = T(1.0) / r;
  return {dx, dy, dz, r, inv_r, contact_distance - r};
}

// Normal relative velocity v_ij . n_ij of the true velocities: the peculiar
// part du_ij plus the affine flow gammadot r_ij,y e_x across the pair. For a
// Lees-Edwards image r_ij,y carries n_y L, so this includes the image's
// streaming velocity n_y gammadot L e_x (Box::image_velocity).
template <class T>
[[gnu::always_inline]] inline T normal_velocity(const PairGeometry<T>& g, T dvx, T dvy, T dvz, T gammadot) {
  return (dvx * g.dx + dvy * g.dy + dvz * g.dz + gammadot * g.dy * g.dx) * g.inv_r;
}

// x where the pair touches (zeta > 0), else 0.
inline double where_touching(double zeta, double x) { return zeta > 0 ? x : 0.0; }

// Frictionless linear spring-dashpot: f_ij = (k zeta - eta v_n) n_ij.
struct SpringDashpot {
  static constexpr bool uses_velocity = true;
  static constexpr bool virials = true;  // the pair sums include the virials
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

  // Force on i divided by r (so f_ij = r_ij * this), before the contact
  // test; vn = normal_velocity(g, ...).
  template <class T>
  T force_over_r(const PairGeometry<T>& g, T vn) const {
    return (T(stiffness) * g.zeta - T(damping) * vn) * g.inv_r;
  }
  // Its spring and dashpot parts, for the virials.
  template <class T>
  T elastic_over_r(const PairGeometry<T>& g) const { return T(stiffness) * g.zeta * g.inv_r; }
  template <class T>
  T damping_over_r(const PairGeometry<T>& g, T vn) const { return T(0.0) - T(damping) * vn * g.inv_r; }
  // U = k zeta^2 / 2, whose gradient is the spring part.
  template <class T>
  T energy(T zeta) const { return T(0.5 * stiffness) * zeta * zeta; }
};

// The velocity-free case: the harmonic energy U = k zeta^2 / 2 and its
// force, what the minimisers see (docs/physics.md section 3, AQS).
struct Harmonic {
  static constexpr bool uses_velocity = false;
  static constexpr bool virials = true;
  double stiffness = 1.0;

  template <class T>
  T force_over_r(const PairGeometry<T>& g, T) const { return elastic_over_r(g); }
  template <class T>
  T elastic_over_r(const PairGeometry<T>& g) const { return T(stiffness) * g.zeta * g.inv_r; }
  template <class T>
  T damping_over_r(const PairGeometry<T>&, T) const { return T(0.0); }
  template <class T>
  T energy(T zeta) const { return T(0.5 * stiffness) * zeta * zeta; }
};

// The harmonic law whose pair sums hold the energy, the contacts and the
// contact-force sum only: what a minimiser needs at every evaluation (the
// virials are wanted once, at the minimum).
struct HarmonicEnergyOnly : Harmonic {
  static constexpr bool virials = false;
};

}  // namespace granflow
