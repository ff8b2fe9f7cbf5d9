// The initial state: the 50:50 binary mixture at volume fraction phi, random
// positions from a seeded generator (tag t is large when t is odd).
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

#include "box.hpp"
#include "particles.hpp"

namespace granflow {

constexpr double kSmallRadius = 0.5;  // R_S, the length unit of docs/physics.md

template <int D>
double particle_volume(double r) {
  return D == 3 ? 4.0 / 3.0 * M_PI * r * r * r : M_PI * r * r;
}

template <int D>
double box_length_for(std::int64_t n, double size_ratio, double phi) {
  const double v = 0.5 * double(n) * (particle_volume<D>(kSmallRadius) + particle_volume<D>(kSmallRadius * size_ratio));
  return std::pow(v / phi, 1.0 / D);
}

template <int D>
double volume_fraction(const Particles<D>& p, const Box<D>& box) {
  double v = 0;
  for (double r : p.radius) v += particle_volume<D>(r);
  return v / box.volume();
}

// Uniform double in [0, 1) from the top 53 bits: the same on every platform
// (std::uniform_real_distribution is not).
inline double unit_uniform(std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; }

template <int D>
Particles<D> random_mixture(std::int64_t n, double size_ratio, const Box<D>& box, std::uint64_t seed) {
  Particles<D> p;
  p.resize(std::size_t(n));
  std::mt19937_64 gen(seed);
  for (std::int64_t t = 0; t < n; ++t) {
    p.tag[t] = t;
    p.species[t] = int(t % 2);
    p.radius[t] = p.species[t] ? kSmallRadius * size_ratio : kSmallRadius;
    for (int a = 0; a < D; ++a) p.position[t][a] = unit_uniform(gen) * box.L;
  }
  return p;
}

}  // namespace granflow
