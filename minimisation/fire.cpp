#include "fire.hpp"

#include <algorithm>
#include <cmath>

#include "evaluator.hpp"
#include "reduce.hpp"

namespace granflow::minimisation {

namespace {

double dot(std::span<const double> a, std::span<const double> b) {
  return blocked_sums<1>(a.size(), [&](std::size_t begin, std::size_t end) {
    return std::array<double, 1>{lane_sum(begin, end, [&](std::size_t i) { return a[i] * b[i]; })};
  })[0];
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
    const bool downhill_step = dot(f, v) > 0;
    if (downhill_step) {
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
    }

    // Semi-implicit Euler: velocity from the current force, then mixing
    // towards the force direction with the updated |v|, then position.
    // Passes are fused so that a step reads the arrays few times.
    const double f2 = point.norms.two_norm * point.norms.two_norm;
    double v2;
    if (downhill_step) {
      v2 = blocked_sums<1>(n, [&](std::size_t begin, std::size_t end) {
             return std::array<double, 1>{lane_sum(begin, end, [&](std::size_t i) {
               v[i] += dt * f[i];
               return v[i] * v[i];
             })};
           })[0];
    } else {
      // Half step back (the last move overshot the valley floor), then
      // restart from rest: the kick gives v = dt F.
      for_each_index(n, [&](std::size_t i) {
        x[i] -= 0.5 * dt * v[i];
        v[i] = dt * f[i];
      });
      v2 = dt * dt * f2;
    }
    const double keep = 1.0 - alpha, towards_f = f2 > 0 ? alpha * std::sqrt(v2 / f2) : 0.0;
    const double vmax2 = blocked_reduce<1>(
        n,
        [&](std::size_t begin, std::size_t end) {
          double m = 0;
          for (std::size_t i = begin; i < end; i += std::size_t(d)) {
            double p2 = 0;
            for (int a = 0; a < d; ++a) {
              double& w = v[i + a];
              w = keep * w + towards_f * f[i + a];
              p2 += w * w;
            }
            m = std::max(m, p2);
          }
          return std::array<double, 1>{m};
        },
        [](std::array<double, 1>& t, const std::array<double, 1>& q) { t[0] = std::max(t[0], q[0]); })[0];
    // Cap the largest particle displacement by slowing all particles down:
    // x then moves by exactly dt v, and the cap can only remove kinetic
    // energy. (Shortening the step instead, with v kept, lets v grow while x
    // lags behind, and the run escapes along the soft directions.)
    const double vmax = std::sqrt(vmax2);
    if (dt * vmax > max_step) {
      const double slow = max_step / (dt * vmax);
      for_each_index(n, [&](std::size_t i) {
        v[i] *= slow;
        x[i] += dt * v[i];
      });
    } else {
      for_each_index(n, [&](std::size_t i) { x[i] += dt * v[i]; });
    }

    point = eval.evaluate(x, f);
    if (!point.finite) return eval.result(Status::non_finite, step, point);
    if (point.converged) return eval.result(Status::converged, step, point);
  }
}

}  // namespace granflow::minimisation
