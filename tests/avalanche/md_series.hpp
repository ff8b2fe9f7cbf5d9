// Synthetic MD-like energy series for the threshold tests: U rises by a
// loading step per sample, falls by avalanches of known tau and d_f
// (synthetic.hpp's law, spread over 1-3 samples) at random samples, and
// carries white noise whose amplitude grows like sqrt N = (L/L0)^(d/2), as
// the measured median |dU| does (docs/physics.md section 6).
#pragma once
#include <random>
#include <string>
#include <vector>

#include "avalanche/md_events.hpp"
#include "avalanche/run_events.hpp"
#include "avalanche/units.hpp"
#include "synthetic.hpp"

namespace granflow::avalanche::testing {

inline constexpr double kTestMeanDiameter = 1.2;  // d_m of the default mixture, R_S = 0.5 and R_L = 0.7

struct SeriesSpec {
  Truth truth;
  int dimension = 3;
  double noise0 = 0.1;  // noise std at L = L0, in units of the smallest avalanche
  double l0 = 8;
  double rate = 0.05;  // avalanches per sample
  std::size_t samples = 20000;
  double strain_end = 2.0;  // strain grows linearly from 0
};

inline EnergySeries md_like_series(double box_length, const SeriesSpec& spec, std::mt19937_64& rng) {
  const double sigma = spec.noise0 * std::pow(box_length / spec.l0, 0.5 * spec.dimension);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> spread(1, 3);
  EnergySeries s;
  double clean = 0;
  int left = 0;           // samples left in the current avalanche
  double per_sample = 0;  // its fall per sample
  for (std::size_t i = 0; i < spec.samples; ++i) {
    if (left == 0 && u(rng) < spec.rate) {
      left = spread(rng);
      per_sample = draw_size(box_length, spec.truth, rng) / left;
    }
    if (left > 0) {
      clean -= per_sample;
      --left;
    } else {
      clean += sigma;  // loading: a drift of the noise's size
    }
    s.step.push_back(static_cast<std::int64_t>(10 * i));
    s.time.push_back(0.05 * static_cast<double>(i));
    s.strain.push_back(spec.strain_end * static_cast<double>(i) / static_cast<double>(spec.samples));
    s.potential_energy.push_back(clean + noise(rng));
    s.shear_stress.push_back(1e-3 * clean);
  }
  return s;
}

// Runs of every size, as fssa loads them (box lengths in code units, so
// that L in d_m is the given size).
inline std::vector<RunEvents> md_like_runs(const std::vector<double>& sizes, int runs, const SeriesSpec& spec,
                                           const LoadOptions& load, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<RunEvents> out;
  for (double L : sizes)
    for (int k = 0; k < runs; ++k) {
      RunEvents r;
      r.path = "synthetic_L" + std::to_string(static_cast<int>(L)) + "_" + std::to_string(k) + ".h5";
      r.route = "md";
      r.dimension = spec.dimension;
      r.mean_diameter = kTestMeanDiameter;
      r.box_length = L * kTestMeanDiameter;
      detect_md_events(r, md_like_series(L, spec, rng), load);
      out.push_back(std::move(r));
    }
  return out;
}

}  // namespace granflow::avalanche::testing
