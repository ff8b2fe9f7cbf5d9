// What a minimiser sees of a system: an energy U(x) and its force F = -grad U
// on a flat array of N*d coordinates (particle i owns entries [d i, d i + d)).
//
// Who owns the positions: the minimiser. x is the minimiser's array of
// continuous coordinates; it is never wrapped into the box and its particle
// order never changes during one minimise() call. An engine adapter copies x
// into its own arrays on each evaluate(), in whatever order and image it
// keeps them (a pair list that sorts particles at a rebuild keeps a
// permutation and a per-particle lattice shift, x_k = r_perm[k] + shift_k),
// and runs its displacement rebuild test there. evaluate() must therefore
// accept any x: line searches and ODE stages probe points that are never
// accepted, so a "per accepted step" hook would not see every position the
// forces are asked for.
//
// Contract of every Minimiser: on return (except for Status::non_finite),
// the last evaluate() call was at the returned x, so an adapter's internal
// state (positions, pair list, forces) matches the result and the driver can
// take the virial from it without another evaluation.
#pragma once
#include <cstddef>
#include <limits>
#include <optional>
#include <span>

namespace granflow::minimisation {

class Objective {
 public:
  virtual ~Objective() = default;

  // Number of particles N and dimension d; size() = N d.
  virtual std::size_t particles() const = 0;
  virtual int dimension() const = 0;
  std::size_t size() const { return particles() * std::size_t(dimension()); }

  // U at x; writes force = -grad U (same layout as x). May return a
  // non-finite U or force: the minimisers stop with Status::non_finite.
  virtual double evaluate(std::span<const double> x, std::span<double> force) = 0;

  // Largest displacement of one particle per step that the objective wants
  // (e.g. a fraction of the pair-list skin or of the smallest radius, so an
  // inertial step cannot tunnel through a contact). FIRE caps its steps to
  // it; infinity means no cap from the objective.
  virtual double max_step_hint() const { return std::numeric_limits<double>::infinity(); }

  // The force scale of the relative convergence test at the last evaluated
  // point: the mean magnitude of the contact forces, k_s <zeta> over
  // contacts (0 with no contacts). nullopt: the objective has no such scale
  // and only the absolute test applies to it.
  virtual std::optional<double> force_scale() const { return std::nullopt; }
};

}  // namespace granflow::minimisation
