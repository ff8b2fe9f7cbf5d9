// Synthetic states for the analysis tests: random or lattice positions in a
// sheared box, random or prescribed fields.
#pragma once
#include <cmath>
#include <random>

#include "analysis/snapshot.hpp"

namespace granflow::analysis::test {

// N uniform random positions (wrapped), Gaussian field of unit variance.
template <int D>
Snapshot<D> random_snapshot(std::size_t n, double L, double offset, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  Snapshot<D> s;
  s.box.L = L;
  s.box.offset = offset;
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> f, u;
    for (int a = 0; a < D; ++a) {
      f[a] = uni(rng);
      u[a] = gauss(rng);
    }
    Vec<D> r;
    for (int m = 0; m < D; ++m) r += s.box.lattice_vector(m) * f[m];
    s.position.push_back(s.box.wrap(r));
    s.field.push_back(u);
    s.radius.push_back(i % 2 ? 0.7 : 0.5);
  }
  return s;
}

// A simple lattice of `per_side`^D points along the (sheared) lattice
// vectors, zero field.
template <int D>
Snapshot<D> lattice_snapshot(int per_side, double L, double offset) {
  Snapshot<D> s;
  s.box.L = L;
  s.box.offset = offset;
  const std::size_t n = std::size_t(std::pow(per_side, D));
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> r;
    std::size_t c = i;
    for (int m = 0; m < D; ++m) {
      r += s.box.lattice_vector(m) * ((double(c % per_side) + 0.25) / per_side);
      c /= per_side;
    }
    s.position.push_back(s.box.wrap(r));
    s.field.push_back(Vec<D>{});
    s.radius.push_back(0.5);
  }
  return s;
}

}  // namespace granflow::analysis::test
