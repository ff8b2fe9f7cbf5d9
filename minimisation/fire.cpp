#include "fire.hpp"

#include <algorithm>
#include <cmath>

#include "evaluator.hpp"
#include "reduce.hpp"

namespace granflow::minimisation {

namespace {

double dot(std::span<const double> a, std::span<const double> b) {
  return blocked_sums<1>(a.size(), [&](std::size_t begin, std::size_t end) {
    double s = 0;
    for (std::size_t i = begin; i < end; ++i) s += a[i] * b[i];
    return std::array<double, 1>{s};
  })[0];
}

// max_i |v_i|^2 over particles of d entries.
double max_particle_norm2(std::span<const double> v, int d) {
  return blocked_reduce<1>(
      v.size(),
      [&](std::size_t begin, std::size_t end) {
        double m = 0;
        for (std::size_t i = begin; i < end; i += std::size_t(d)) {
          double p2 = 0;
          for (int a = 0; a < d; ++a) p2 += v[i + a] * v[i + a];
          m = std::max(m, p2);
        }
        return std::array<double, 1>{m};
      },
      [](std::array<double, 1>& t, const std::array<double, 1>& p) { t[0] = std::max(t[0], p[0]); })[0];
}

}  // namespace

MinimiserResult Fire::minimise(Objective& objective, std::span<double> x, const MinimiserSettings& settings) {
  detail::check_arguments(objective, x, settings);
  const FireSettings& p = settings.fire;
  const int d = objective.dimension();
  const std::size_t n = x.size();
  force_.assign(n, 0.0);
  velocity_.assign(n, 0.0);
  std::span<double> f(force_), v(velocity_);
  const double max_step = std::min(p.max_step, objective.max_step_hint());

  Evaluator eval(objective, settings);
  Evaluator::Point point = eval.evaluate(x, f);
  if (!point.finite) return eval.result(Status::non_finite, 0, point);
  if (point.converged) return eval.result(Status::converged, 0, point);

  double dt = p.dt_start, alpha = p.alpha_start;
  int downhill = 0, uphill = 0;  // consecutive steps with P > 0 and with P <= 0
  for (std::int64_t step = 1;; ++step) {
    if (step > settings.max_iterations || eval.budget_exhausted())
      return eval.result(Status::max_iterations, step - 1, point);

    // Power P = F . v decides between speeding up and restarting.
    if (dot(f, v) > 0) {
      uphill = 0;
      if (++downhill > p.n_delay) {
        dt = std::min(dt * p.f_inc, p.dt_max);
        alpha *= p.f_alpha;
      }
    } else {
      downhill = 0;
      if (++uphill > p.max_uphill) return eval.result(Status::stalled, step - 1, point);
      // Early uphill steps (from v = 0 at the start) must not shrink dt.
      if (!(p.initial_delay && step < p.n_delay)) {
        if (dt * p.f_dec >= p.dt_min) dt *= p.f_dec;
        alpha = p.alpha_start;
      }
      // Half step back: the last move overshot the valley floor.
      for_each_index(n, [&](std::size_t i) { x[i] -= 0.5 * dt * v[i]; v[i] = 0.0; });
    }

    // Semi-implicit Euler: velocity from the current force, then mixing
    // towards the force direction with the updated |v|, then position.
    for_each_index(n, [&](std::size_t i) { v[i] += dt * f[i]; });
    const double v2 = dot(v, v), f2 = point.norms.two_norm * point.norms.two_norm;
    if (f2 > 0) {
      const double keep = 1.0 - alpha, towards_f = alpha * std::sqrt(v2 / f2);
      for_each_index(n, [&](std::size_t i) { v[i] = keep * v[i] + towards_f * f[i]; });
    }
    // Cap the largest particle displacement by slowing all particles down:
    // x then moves by exactly dt v, and the cap can only remove kinetic
    // energy. (Shortening the step instead, with v kept, lets v grow while x
    // lags behind, and the run escapes along the soft directions.)
    const double vmax = std::sqrt(max_particle_norm2(v, d));
    if (dt * vmax > max_step) {
      const double slow = max_step / (dt * vmax);
      for_each_index(n, [&](std::size_t i) { v[i] *= slow; });
    }
    for_each_index(n, [&](std::size_t i) { x[i] += dt * v[i]; });

    point = eval.evaluate(x, f);
    if (!point.finite) return eval.result(Status::non_finite, step, point);
    if (point.converged) return eval.result(Status::converged, step, point);
  }
}

}  // namespace granflow::minimisation
