// The contact laws (docs/physics.md section 2) as small evaluators: parameters in
// a plain struct, one pair's geometry in, force and energy out. Every place
// that evaluates a contact (the scalar and the SIMD pair kernels, the
// observables, the minimisers' energy) calls these, so the law is written
// once. T is double or a SIMD lane type with the same operators.
//
// What a law provides is the concept ContactLaw below; the pair kernels and
// sums (pair_kernel.hpp, forces.hpp) are templates constrained by it, so a
// law is chosen once per force pass (with_law) and never per pair.
#pragma once
#include <cmath>
#include <concepts>
#include <type_traits>

#include "simd.hpp"

namespace granflow {

// The separation r_ij = r_i - r_j of a stored pair and what the laws need.
template <class T>
struct PairGeometry {
  T dx, dy, dz;  // r_ij (dz = 0 in 2D)
  T r, inv_r;
  T zeta;  // overlap R_i + R_j - r; a contact when > 0
  // The radii R_i and R_j, for a law that reads them (Hertz's R_eff); the
  // others leave them unread, so they cost nothing there.
  T radius_i{}, radius_j{};
};

template <class T>
[[gnu::always_inline]] inline PairGeometry<T> pair_geometry(T dx, T dy, T dz, T contact_distance) {
  using std::sqrt;
  const T r = sqrt(dx * dx + dy * dy + dz * dz);
  const T inv_r = T(1.0) / r;
  return {dx, dy, dz, r, inv_r, contact_distance - r};
}

// The same with the radii recorded (contact distance R_i + R_j).
template <class T>
[[gnu::always_inline]] inline PairGeometry<T> pair_geometry(T dx, T dy, T dz, T contact_distance, T radius_i,
                                                            T radius_j) {
  PairGeometry<T> g = pair_geometry(dx, dy, dz, contact_distance);
  g.radius_i = radius_i;
  g.radius_j = radius_j;
  return g;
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
  double stiffness = 1.0;                // k_s
  double damping = 0.0;                  // eta

  // eta for restitution e of a binary collision of two particles of mass m
  // (reduced mass m/2): e = exp(-pi / sqrt(2 m k / eta^2 - 1)).
  static SpringDashpot from_restitution(double k, double e, double mass = 1.0) {
    SpringDashpot c;
    c.stiffness = k;
    if (e >= 1.0) {
      c.damping = 0.0;
      return c;
    }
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
  T elastic_over_r(const PairGeometry<T>& g) const {
    return T(stiffness) * g.zeta * g.inv_r;
  }
  template <class T>
  T damping_over_r(const PairGeometry<T>& g, T vn) const {
    return T(0.0) - T(damping) * vn * g.inv_r;
  }
  // U = k zeta^2 / 2, whose gradient is the spring part.
  template <class T>
  T energy(const PairGeometry<T>& g) const {
    return T(0.5 * stiffness) * g.zeta * g.zeta;
  }
};

// The velocity-free case: the harmonic energy U = k zeta^2 / 2 and its
// force, what the minimisers see (docs/physics.md section 3, AQS).
struct Harmonic {
  static constexpr bool uses_velocity = false;
  static constexpr bool virials = true;
  double stiffness = 1.0;

  template <class T>
  T force_over_r(const PairGeometry<T>& g, T) const {
    return elastic_over_r(g);
  }
  template <class T>
  T elastic_over_r(const PairGeometry<T>& g) const {
    return T(stiffness) * g.zeta * g.inv_r;
  }
  template <class T>
  T damping_over_r(const PairGeometry<T>&, T) const {
    return T(0.0);
  }
  template <class T>
  T energy(const PairGeometry<T>& g) const {
    return T(0.5 * stiffness) * g.zeta * g.zeta;
  }
};

// The harmonic law whose pair sums hold the energy, the contacts and the
// contact-force sum only: what a minimiser needs at every evaluation (the
// virials are wanted once, at the minimum).
struct HarmonicEnergyOnly : Harmonic {
  static constexpr bool virials = false;
};

// The frictionless Hertzian spring-dashpot of LAMMPS's gran/hertz/history
// (zero tangential force): the linear law's spring and dashpot times
// sqrt(zeta R_eff), R_eff = R_i R_j / (R_i + R_j),
//   f_ij = sqrt(zeta R_eff) (k zeta - eta v_n) n_ij,
//   U = (2/5) k sqrt(R_eff) zeta^(5/2) = (2/5) k zeta^2 sqrt(zeta R_eff).
// k and eta are the linear law's (contact.stiffness, and eta from
// contact.restitution as for the linear law; docs/physics.md section 2).
// The overlap under the root is clipped at 0, so a pair apart gives no NaN
// (its force is then discarded by where_touching anyway).
struct HertzSpringDashpot {
  static constexpr bool uses_velocity = true;
  static constexpr bool virials = true;
  double stiffness = 1.0;  // k_s: the spring is k_s sqrt(R_eff zeta) zeta
  double damping = 0.0;    // eta: the dashpot is eta sqrt(R_eff zeta) v_n

  // sqrt(zeta R_eff), 0 apart.
  template <class T>
  static T hertz_factor(const PairGeometry<T>& g) {
    using std::sqrt;
    return sqrt(where_touching(g.zeta, g.zeta) * (g.radius_i * g.radius_j / (g.radius_i + g.radius_j)));
  }
  template <class T>
  T force_over_r(const PairGeometry<T>& g, T vn) const {
    return (T(stiffness) * g.zeta - T(damping) * vn) * hertz_factor(g) * g.inv_r;
  }
  template <class T>
  T elastic_over_r(const PairGeometry<T>& g) const {
    return T(stiffness) * g.zeta * hertz_factor(g) * g.inv_r;
  }
  template <class T>
  T damping_over_r(const PairGeometry<T>& g, T vn) const {
    return T(0.0) - T(damping) * vn * hertz_factor(g) * g.inv_r;
  }
  template <class T>
  T energy(const PairGeometry<T>& g) const {
    return T(0.4 * stiffness) * g.zeta * g.zeta * hertz_factor(g);
  }
};

// Its velocity-free form: the Hertz energy and force, what the minimisers see.
struct Hertz {
  static constexpr bool uses_velocity = false;
  static constexpr bool virials = true;
  double stiffness = 1.0;

  template <class T>
  T force_over_r(const PairGeometry<T>& g, T) const {
    return elastic_over_r(g);
  }
  template <class T>
  T elastic_over_r(const PairGeometry<T>& g) const {
    return T(stiffness) * g.zeta * HertzSpringDashpot::hertz_factor(g) * g.inv_r;
  }
  template <class T>
  T damping_over_r(const PairGeometry<T>&, T) const {
    return T(0.0);
  }
  template <class T>
  T energy(const PairGeometry<T>& g) const {
    return T(0.4 * stiffness) * g.zeta * g.zeta * HertzSpringDashpot::hertz_factor(g);
  }
};

struct HertzEnergyOnly : Hertz {
  static constexpr bool virials = false;
};

// What a contact law provides, for T = double (every lane type must give the
// same bits, pair_kernel.hpp): whether its force reads the velocities (then
// the kernel packs them and passes v_n, else v_n = 0), whether the pair
// sums include the virials, and of one pair's geometry: the force on i over
// r (f_ij = r_ij * force_over_r) and its spring and dashpot parts (the
// virials; force = elastic + damping), and the energy whose gradient is the
// spring part. Each is evaluated before the contact test (zeta > 0), which
// the kernel applies after, so a law must give finite values apart.
template <class L>
concept ContactLaw = std::copyable<L> && requires(const L& law, const PairGeometry<double>& g, double vn) {
  typename std::bool_constant<L::uses_velocity>;  // compile-time flags
  typename std::bool_constant<L::virials>;
  { law.force_over_r(g, vn) } -> std::same_as<double>;
  { law.elastic_over_r(g) } -> std::same_as<double>;
  { law.damping_over_r(g, vn) } -> std::same_as<double>;
  { law.energy(g) } -> std::same_as<double>;
};

static_assert(ContactLaw<SpringDashpot> && ContactLaw<Harmonic> && ContactLaw<HarmonicEnergyOnly>);
static_assert(ContactLaw<HertzSpringDashpot> && ContactLaw<Hertz> && ContactLaw<HertzEnergyOnly>);

// The law of `contact.law` (ContactConfig::law; its names are the config's).
enum class ContactLawKind { linear, hertz };

// Calls f(law) with the law of `kind` made of the linear law's parameters
// (k and eta; k alone for the velocity-free form): the one place a run's law
// is chosen, once per force pass, so f's kernels are compiled per law.
template <class F>
[[gnu::always_inline]] inline decltype(auto) with_law(ContactLawKind kind, const SpringDashpot& linear, F&& f) {
  if (kind == ContactLawKind::hertz) return f(HertzSpringDashpot{linear.stiffness, linear.damping});
  return f(linear);
}
template <class F>
[[gnu::always_inline]] inline decltype(auto) with_law(ContactLawKind kind, const Harmonic& linear, F&& f) {
  if (kind == ContactLawKind::hertz) return f(Hertz{linear.stiffness});
  return f(linear);
}

// A velocity-free law's form without virials (a minimiser's evaluations).
inline HarmonicEnergyOnly energy_only(const Harmonic& law) { return HarmonicEnergyOnly{law}; }
inline HertzEnergyOnly energy_only(const Hertz& law) { return HertzEnergyOnly{law}; }

}  // namespace granflow
