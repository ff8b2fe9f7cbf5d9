// Data layout shared by the pair list (which sizes it) and the force kernel.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "balance.hpp"

namespace granflow {

// One particle's position, radius and velocity in one cache line.
struct alignas(64) PackedParticle {
  double x, y, z, radius, vx, vy, vz, unused;
};

// The record of a velocity-free law (the minimisers'): position and radius
// only, half the bytes to write and read per evaluation.
struct alignas(32) PackedPosition {
  double x, y, z, radius;
};

// Pair sums are made per block of this many consecutive particles (the
// stored pairs whose first member they are), and a thread of the force pass
// takes whole blocks.
constexpr std::int64_t kSumParticles = 64;

// Symmetric tensor components in the order xx, yy, zz, xy, xz, yz.
constexpr int kSymmetric = 6;

// Sums over the contacts of one block of stored pairs.
struct PairSums {
  double energy = 0;
  std::array<double, kSymmetric> virial_elastic{};  // sum r_a f_b of the spring part
  std::array<double, kSymmetric> virial_damping{};  // and of the dashpot part
  double elastic_force = 0;  // sum of the spring force (k zeta linear): the mean contact force is this / contacts
  std::int64_t contacts = 0;
};

// A stored pair's force on its first member, padded to one aligned
// 4-double load.
struct alignas(32) PairForce {
  double x, y, z, zero;
};

struct ForceScratch {
  // The records the laws evaluated on this list read (forces_in_team sizes
  // each on first use; a list the minimisers alone use never holds the
  // 64-byte ones).
  std::vector<PackedParticle> particles;
  std::vector<PackedPosition> positions;
  BalancedShares shares;  // the threads' split of the force pass, in blocks of particles
  // The velocity-free laws' two-pass form (forces.hpp): per stored pair
  // the force on its first member, and the split of the gather. Sized on
  // first use, so an MD list never holds it.
  std::vector<PairForce> pair_force;
  BalancedShares gather_shares;
  std::vector<PairSums> block_sums;  // per block of kSumParticles particles

  // The records law Law reads.
  template <class Law>
  auto& records_for() {
    if constexpr (Law::uses_velocity)
      return particles;
    else
      return positions;
  }
  template <class Law>
  const auto& records_for() const {
    if constexpr (Law::uses_velocity)
      return particles;
    else
      return positions;
  }

  void resize(std::size_t n) {
    if (!particles.empty()) particles.resize(n);
    if (!positions.empty()) positions.resize(n);
    block_sums.resize((n + kSumParticles - 1) / kSumParticles);
  }
};

}  // namespace granflow
