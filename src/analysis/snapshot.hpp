// One analysed state: the sheared box, wrapped positions, the per-particle
// nonaffine field (MD velocity or AQS displacement) and radii, in tag order.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "box.hpp"
#include "vec.hpp"

namespace granflow::analysis {

template <int D>
struct Snapshot {
  Box<D> box;                    // offset = the frame's (folded) Lees-Edwards offset
  std::vector<Vec<D>> position;  // wrapped into the primary cell
  std::vector<Vec<D>> field;     // du: nonaffine velocity or displacement
  std::vector<double> radius;
  double strain = 0;
  std::int64_t step = 0;

  std::size_t size() const { return position.size(); }
};

// Components of the vorticity: a vector in 3D, the scalar z part in 2D.
template <int D>
constexpr int kOmegaComponents = D == 3 ? 3 : 1;

}  // namespace granflow::analysis
