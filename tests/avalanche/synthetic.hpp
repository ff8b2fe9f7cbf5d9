// Synthetic avalanche catalogues with a known scaling form, for the tests:
// P_L(S) ~ S^-tau f(S / L^d_f) on S >= 1 with f(x) = (1 + x/(tau-1)) e^-x.
// This f (a bump, as measured scaling functions have) makes the integral of
// u^-tau (1 - f(u)) vanish, so the normalisation of P_L depends on L only at
// order L^-d_f: the finite-size form the fit assumes holds to about 1/L^d_f.
#pragma once
#include <cmath>
#include <random>
#include <vector>

#include "avalanche/bootstrap.hpp"

namespace granflow::avalanche::testing {

struct Truth {
  double tau = 1.3, d_f = 1.5;
};

inline double scaling_function(double x, double tau) { return (1 + x / (tau - 1)) * std::exp(-x); }

// One event size by rejection from the Pareto law S^-tau on [1, inf).
inline double draw_size(double box_length, const Truth& t, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double a = 1 / (t.tau - 1);
  const double f_max = a > 1 ? a * std::exp(-(1 - 1 / a)) : 1.0;
  const double cutoff = std::pow(box_length, t.d_f);
  for (;;) {
    const double s = std::pow(1 - u(rng), -1 / (t.tau - 1));
    if (u(rng) * f_max <= scaling_function(s / cutoff, t.tau)) return s;
  }
}

inline std::vector<SizeRuns> draw_catalogues(const std::vector<double>& sizes, int runs, int events_per_run,
                                             const Truth& t, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<SizeRuns> out;
  for (double L : sizes) {
    SizeRuns s;
    s.box_length = L;
    for (int r = 0; r < runs; ++r) {
      std::vector<double> run;
      for (int e = 0; e < events_per_run; ++e) run.push_back(draw_size(L, t, rng));
      s.runs.push_back(std::move(run));
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace granflow::avalanche::testing
