// Data layout shared by the pair list (which sizes it) and the force kernel.
#pragma once
#include <cstdint>
#include <vector>

namespace granflow {

// One particle's position, radius and velocity in one cache line.
struct alignas(64) PackedParticle {
  double x, y, z, radius, vx, vy, vz, unused;
};

struct ForceScratch {
  std::vector<PackedParticle> particles;
  std::vector<double> fx, fy, fz;  // per stored pair: force on the first member

  void resize(std::size_t n, std::size_t pairs) {
    particles.resize(n);
    fx.resize(pairs);
    fy.resize(pairs);
    fz.resize(pairs);
  }
};

}  // namespace granflow
