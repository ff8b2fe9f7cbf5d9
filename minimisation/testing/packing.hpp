// Deterministic random states for tests: a 50:50 mixture of radii 0.5 and
// 0.7 at packing fraction phi in a periodic box, positions from SplitMix64
// (fixed arithmetic, the same on every platform, unlike std distributions).
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "harmonic_spheres.hpp"

namespace granflow::minimisation::landscape {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : s_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  std::uint64_t s_;
};

struct RandomPacking {
  HarmonicSpheres objective;
  std::vector<double> x;
};

inline RandomPacking random_packing(int d, std::size_t n, double phi, std::uint64_t seed) {
  std::vector<double> radius(n);
  double volume = 0;
  for (std::size_t i = 0; i < n; ++i) {
    radius[i] = i % 2 == 0 ? 0.5 : 0.7;
    volume += d == 3 ? 4.0 / 3.0 * M_PI * std::pow(radius[i], 3) : M_PI * radius[i] * radius[i];
  }
  const double box = std::pow(volume / phi, 1.0 / d);
  SplitMix64 rng(seed);
  std::vector<double> x(n * std::size_t(d));
  for (double& c : x) c = box * rng.uniform();
  return {HarmonicSpheres(d, std::move(radius), box), std::move(x)};
}

}  // namespace granflow::minimisation::landscape
