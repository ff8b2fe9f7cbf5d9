// Vortex clusters (docs/physics.md 5): particles in contact (zeta_ij > 0) join
// one cluster when the angle between omega_i and omega_j is below theta_c;
// clusters are the connected components over all periodic images (union-
// find over contact pairs found with minimum images). Polar order psi_k =
// |sum_(i in k) omega_i / |omega_i|| / N_k.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/snapshot.hpp"

namespace granflow::analysis {

struct Clusters {
  std::vector<std::int64_t> label;  // [N], 0..count-1 in order of first particle
  std::vector<std::int64_t> size;   // [count]
  std::vector<double> psi;          // [count]
};

// Contact pairs i < j (every image with r_ij < R_i + R_j).
template <int D>
std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs(const Snapshot<D>& s);

// omega: [N * kOmegaComponents<D>].
template <int D>
Clusters vortex_clusters(const Snapshot<D>& s, const std::vector<double>& omega, double theta_c);

// |sum of unit vectors| / count for the listed vectors of `components` each.
double polar_order(const std::vector<double>& vectors, int components, const std::vector<std::int64_t>& members);

}  // namespace granflow::analysis
