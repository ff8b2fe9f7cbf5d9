// The one convergence test on forces that every minimiser uses, and the
// result type they all return.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include "reduce.hpp"

namespace granflow::minimisation {

// Norms of a force vector of N particles in d dimensions.
struct ForceNorms {
  double max_particle = 0;  // max_i |F_i|, |F_i| the Euclidean norm of particle i's d entries
  double two_norm = 0;      // |F|_2 over all N d entries (LAMMPS's ftol uses this one)
  bool finite = true;       // false if any entry is NaN or inf (or its square overflows)
};

// One pass over the forces. Thread-count invariant (reduce.hpp): the sum of
// squares is blocked and a max does not depend on order.
inline ForceNorms force_norms(std::span<const double> force, int d) {
  const auto r = blocked_reduce<2>(
      force.size(),
      [&](std::size_t begin, std::size_t end) {
        double sum2 = 0, max2 = 0;
        for (std::size_t i = begin; i < end; i += std::size_t(d)) {
          double p2 = 0;
          for (int a = 0; a < d; ++a) p2 += force[i + a] * force[i + a];
          sum2 += p2;
          max2 = std::max(max2, p2);
        }
        return std::array<double, 2>{sum2, max2};
      },
      [](std::array<double, 2>& t, const std::array<double, 2>& p) {
        t[0] += p[0];
        t[1] = std::max(t[1], p[1]);
      });
  ForceNorms n;
  n.finite = std::isfinite(r[0]);  // NaN and inf propagate into the sum of squares
  n.two_norm = std::sqrt(r[0]);
  n.max_particle = std::sqrt(r[1]);
  return n;
}

// Which norm the test bounds.
enum class ForceMeasure {
  max_particle,  // max_i |F_i| (granflow's default: every particle is balanced)
  two_norm,      // |F|_2 of the whole vector, to compare with LAMMPS's ftol
};

// Against what the norm is compared.
enum class ToleranceKind {
  absolute,  // norm <= tolerance, in code units of force (k_s length)
  relative,  // norm <= tolerance * Objective::force_scale(), the mean contact force
};

struct ConvergenceCriterion {
  double tolerance = 1e-11;
  ForceMeasure measure = ForceMeasure::max_particle;
  ToleranceKind kind = ToleranceKind::absolute;

  // The norm the test bounds (the result's residual).
  double residual(const ForceNorms& n) const {
    return measure == ForceMeasure::max_particle ? n.max_particle : n.two_norm;
  }

  // The bound for the residual; scale is the objective's force_scale() at the
  // same point. A relative test on an objective without a scale is a
  // programming error of the caller.
  double threshold(std::optional<double> scale) const {
    if (kind == ToleranceKind::absolute) return tolerance;
    if (!scale) throw std::invalid_argument("relative force tolerance: the objective provides no force scale");
    return tolerance * *scale;
  }

  // "<=" so that a state without contacts (zero force, zero scale) passes
  // the relative test; a NaN residual never passes.
  bool converged(const ForceNorms& n, std::optional<double> scale) const {
    return n.finite && residual(n) <= threshold(scale);
  }

  // Throws std::invalid_argument naming the bad value.
  void validate() const {
    if (!(tolerance > 0) || !std::isfinite(tolerance))
      throw std::invalid_argument("force tolerance must be positive and finite, got " + std::to_string(tolerance));
  }
};

enum class Status {
  converged,       // the force test holds at the returned x
  max_iterations,  // the iteration or force-evaluation budget ran out first
  non_finite,      // the objective returned a non-finite energy or force
  stalled,         // the method could make no further progress (line search or ODE step failed)
  interrupted,     // MinimiserSettings::interrupt asked it to stop (a user's stop request)
};

inline const char* to_string(Status s) {
  switch (s) {
    case Status::converged:
      return "converged";
    case Status::max_iterations:
      return "max_iterations";
    case Status::non_finite:
      return "non_finite";
    case Status::stalled:
      return "stalled";
    case Status::interrupted:
      return "interrupted";
  }
  return "unknown";
}

struct MinimiserResult {
  Status status = Status::stalled;
  // FIRE steps; CVODE steps; for L-BFGS (NLopt exposes no iteration count)
  // the evaluations that lowered the lowest energy so far: every accepted
  // iterate does, so it bounds the iterations from above.
  std::int64_t iterations = 0;
  std::int64_t force_evaluations = 0;  // calls of Objective::evaluate
  double residual = 0;                 // the criterion's norm at the returned x
  double energy = 0;                   // U at the returned x
  double max_force = 0;                // max_i |F_i| at the returned x
  double force_norm = 0;               // |F|_2 at the returned x
};

}  // namespace granflow::minimisation
