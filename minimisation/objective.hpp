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
#include <stdexcept>

#include "team.hpp"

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

  // In-place stepping, optional (FIRE uses it). An objective that keeps the
  // coordinates in arrays of its own (the engine's particles) lends them, with
  // a velocity array that travels with them, so a minimiser steps them where
  // they are instead of copying x in and the force out at every evaluation.
  // The arrays have the layout of x but their own particle order, and
  // evaluate_arrays() may re-sort them (x, v and f alike) and shift x by
  // lattice vectors: take arrays() afresh after each call. Sequence:
  // load_arrays(x), then evaluate_arrays() and steps, then store_arrays(x).
  struct Arrays {
    std::span<double> x, v, f;
  };
  virtual bool has_arrays() const { return false; }
  // x (the minimiser's layout) into the arrays; v = 0.
  virtual void load_arrays(std::span<const double>) { no_arrays(); }
  virtual Arrays arrays() {
    no_arrays();
    return {};
  }
  // The force at the arrays' x into their f, made by all threads of `team`
  // together: each calls it (after its own writes to the arrays), and on
  // return every thread sees all forces and gets the same U. moved bounds
  // the distance any particle moved since the previous call (infinity:
  // unknown), so the objective may skip tests that only matter after large
  // moves. With with_energy false the returned U may be NaN and
  // force_scale() need not follow (then ask energy_of_arrays() at the end).
  // packed: every entry of x written since the previous call went through
  // moved_entries() after its write, and a barrier of the team followed
  // the last of them (the call may then skip a pass and a barrier).
  virtual double evaluate_arrays(const Team& /*team*/, double /*moved*/, bool /*with_energy*/, bool /*packed*/) {
    no_arrays();
    return 0;
  }
  // The calling thread has just written entries [begin, end) of x (whole
  // particles): an objective that keeps its own copy of the positions takes
  // them now, while they are in the thread's cache.
  virtual void moved_entries(std::size_t /*begin*/, std::size_t /*end*/) {}
  // U at the arrays' x, the forces untouched (no force evaluation).
  virtual double energy_of_arrays() {
    no_arrays();
    return 0;
  }
  // The arrays' x back into x (the minimiser's layout); the lent velocity
  // array gets back what it held before load_arrays().
  virtual void store_arrays(std::span<double>) { no_arrays(); }

 private:
  [[noreturn]] static void no_arrays() { throw std::logic_error("Objective: this objective lends no arrays"); }
};

}  // namespace granflow::minimisation
