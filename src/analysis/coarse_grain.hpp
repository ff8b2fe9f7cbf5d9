// Coarse-grained density, velocity and vorticity at the particle positions
// with the unscaled Gaussian Psi(r) = exp(-|r|^2 / w^2), truncated at `cut`
// (docs/physics.md 5). The vorticity's double sum factorises:
//   omega = rho^-2 [ rho sum_i grad Psi_i x du_i - (sum_i grad Psi_i) x (sum_j Psi_j du_j) ],
// so one pass over the neighbours within the cut gives it (O(N)).
#pragma once
#include <vector>

#include "analysis/snapshot.hpp"

namespace granflow::analysis {

template <int D>
struct CoarseFields {
  std::vector<double> rho;    // [N]
  std::vector<Vec<D>> du;     // [N]
  std::vector<double> omega;  // [N * kOmegaComponents<D>] (2D: the z component)
};

// width: the kernel's length (d_m); cut: the truncation radius.
template <int D>
CoarseFields<D> coarse_grain(const Snapshot<D>& s, double width, double cut);

}  // namespace granflow::analysis
