// The affine simple-shear map of docs/physics.md section 3: x -> x + dgamma y for
// every position, delta -> delta + dgamma L for the Lees-Edwards offset. The
// AQS strain step and the MD affine remap both use it.
#pragma once
#include "box.hpp"
#include "particles.hpp"

namespace granflow {

template <int D>
inline void affine_shift(Vec<D>& r, double dgamma) {
  r[0] += dgamma * r[1];
}

// Applies strain increment dgamma to positions and offset (positions stay
// continuous: no wrap, so a pair list's stored images stay valid).
template <int D>
void apply_affine_strain(Particles<D>& p, Box<D>& box, double dgamma) {
  const std::int64_t n = std::int64_t(p.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) affine_shift(p.position[i], dgamma);
  box.offset += dgamma * box.L;
}

}  // namespace granflow
