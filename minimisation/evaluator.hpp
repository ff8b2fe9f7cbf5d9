// The bookkeeping every minimiser shares: it calls the objective, counts the
// calls, applies the force test and the evaluation budget, and builds the
// result, so the three methods cannot disagree on what "converged" means.
#pragma once
#include <cmath>
#include <cstdint>
#include <span>

#include "convergence.hpp"
#include "objective.hpp"
#include "settings.hpp"

namespace granflow::minimisation {

class Evaluator {
 public:
  struct Point {
    double energy = 0;
    ForceNorms norms;
    bool finite = true;
    bool converged = false;
  };

  Evaluator(Objective& objective, const MinimiserSettings& settings) : objective_(objective), settings_(settings) {}

  Point evaluate(std::span<const double> x, std::span<double> force) {
    const double energy = objective_.evaluate(x, force);
    return judge(energy, force_norms(force, objective_.dimension()));
  }

  // The same for an evaluation the minimiser made itself (in place, with
  // the norms taken in its own pass over the force). energy_computed false:
  // the energy is filled in later, finiteness rests on the force.
  Point judge(double energy, const ForceNorms& norms, bool energy_computed = true) {
    ++evaluations_;
    Point p;
    p.energy = energy;
    p.norms = norms;
    p.finite = (!energy_computed || std::isfinite(p.energy)) && p.norms.finite;
    p.converged = p.finite && settings_.convergence.converged(p.norms, objective_.force_scale());
    return p;
  }

  double residual(const Point& p) const { return settings_.convergence.residual(p.norms); }

  // The bound the residual must reach at the point last evaluated.
  double threshold() const { return settings_.convergence.threshold(objective_.force_scale()); }

  std::int64_t evaluations() const { return evaluations_; }
  bool budget_exhausted() const { return evaluations_ >= settings_.max_force_evaluations; }
  // Whether settings.interrupt asked to stop (once true, it stays so). For
  // a minimiser whose decisions one thread takes.
  bool interrupted() const {
    if (!interrupted_ && settings_.interrupt) interrupted_ = settings_.interrupt();
    return interrupted_;
  }
  // Whether the minimiser must end now: budget spent or interrupt asked.
  bool must_stop() const { return budget_exhausted() || interrupted(); }
  // The status of a minimisation that its budget or an interrupt ended.
  Status out_of_budget() const { return interrupted() ? Status::interrupted : Status::max_iterations; }

  MinimiserResult result(Status status, std::int64_t iterations, const Point& p) const {
    MinimiserResult r;
    r.status = status;
    r.iterations = iterations;
    r.force_evaluations = evaluations_;
    r.residual = settings_.convergence.residual(p.norms);
    r.energy = p.energy;
    r.max_force = p.norms.max_particle;
    r.force_norm = p.norms.two_norm;
    return r;
  }

 private:
  Objective& objective_;
  const MinimiserSettings& settings_;
  std::int64_t evaluations_ = 0;
  mutable bool interrupted_ = false;
};

}  // namespace granflow::minimisation
