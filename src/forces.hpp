// Force evaluation: positions and velocities in, forces out, and on request
// the contact sums of the same pass (energy, virials, contacts); no
// integrator inside, so MD and the minimisers share it.
//
// Determinism: pair forces are computed once per pair (half list) and the
// force on i is summed in a fixed order, first over i's own pairs, then over
// the pairs where i is the partner (read back from a per-pair buffer). The
// contact sums are added per fixed block of pairs, blocks in order. Neither
// order depends on the thread count, and asking for the sums changes no force.
#pragma once
#include <omp.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "box.hpp"
#include "contact.hpp"
#include "neighbours.hpp"
#include "pair_kernel.hpp"
#include "particles.hpp"
#include "team.hpp"

namespace granflow {

// Contact sums of one evaluation. Virials are sums over pairs of
// r_ij,a f_ij,b (row-major d x d), split into the spring and dashpot parts.
template <int D>
struct ContactSums {
  double energy = 0;
  std::array<double, D * D> virial_elastic{};
  std::array<double, D * D> virial_damping{};
  double elastic_force = 0;  // sum over contacts of k zeta
  std::int64_t contacts = 0;

  void add(const PairSums& s) {
    // Symmetric component k = (a, b) of xx yy zz xy xz yz.
    constexpr int a_of[kSymmetric] = {0, 1, 2, 0, 0, 1}, b_of[kSymmetric] = {0, 1, 2, 1, 2, 2};
    energy += s.energy;
    elastic_force += s.elastic_force;
    contacts += s.contacts;
    for (int k = 0; k < kSymmetric; ++k) {
      const int a = a_of[k], b = b_of[k];
      if (a >= D || b >= D) continue;
      virial_elastic[a * D + b] += s.virial_elastic[k];
      virial_damping[a * D + b] += s.virial_damping[k];
      if (a != b) {
        virial_elastic[b * D + a] += s.virial_elastic[k];
        virial_damping[b * D + a] += s.virial_damping[k];
      }
    }
  }
};

// Writes particle i's record for the pair kernel.
template <int D>
inline void pack_particle(const Particles<D>& p, std::int64_t i, PackedParticle& r) {
  r.x = p.position[i][0]; r.y = p.position[i][1]; r.z = D == 3 ? p.position[i][D - 1] : 0.0;
  r.radius = p.radius[i];
  r.vx = p.velocity[i][0]; r.vy = p.velocity[i][1]; r.vz = D == 3 ? p.velocity[i][D - 1] : 0.0;
  r.unused = 0.0;
}

// The 32-byte record of a law without velocities.
template <int D>
inline void pack_particle(const Particles<D>& p, std::int64_t i, PackedPosition& r) {
  r.x = p.position[i][0]; r.y = p.position[i][1]; r.z = D == 3 ? p.position[i][D - 1] : 0.0;
  r.radius = p.radius[i];
}

struct NoFollowUp {
  void operator()(std::int64_t) const {}
};

namespace detail {

// The records law Law reads hold the particles' current state.
template <class Law, int D>
bool records_match(const Particles<D>& p, const ForceScratch& scratch) {
  const auto& packed = scratch.records_for<Law>();
  if (packed.size() != p.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::remove_cvref_t<decltype(packed[i])> r;
    pack_particle(p, std::int64_t(i), r);
    const auto& s = packed[i];
    if (r.x != s.x || r.y != s.y || r.z != s.z || r.radius != s.radius) return false;
    if constexpr (Law::uses_velocity)
      if (r.vx != s.vx || r.vy != s.vy || r.vz != s.vz) return false;
  }
  return true;
}

inline std::int64_t pair_blocks(std::int64_t npairs) { return (npairs + kSumPairs - 1) / kSumPairs; }

// Pass 1 over the pairs of blocks [first, last) of kSumPairs pairs: whole
// blocks, so the block sums do not depend on who computes them.
template <int D, bool kSums, class Law>
void block_pairs(const Law& law, const PairKernelInput& in, const PairForces& out, PairSums* sums,
                 std::int64_t first, std::int64_t last) {
  const std::int64_t npairs = in.end;
  PairKernelInput part = in;
  part.begin = std::min(npairs, first * kSumPairs);
  part.end = std::min(npairs, last * kSumPairs);
  pair_forces<D, kSums>(law, part, out, sums);
}

// Pass 1 over the pairs of thread t of nt: an even share of the blocks.
template <int D, bool kSums, class Law>
void thread_pairs(const Law& law, const PairKernelInput& in, const PairForces& out, PairSums* sums, int t, int nt) {
  const std::int64_t nblocks = pair_blocks(in.end);
  block_pairs<D, kSums>(law, in, out, sums, nblocks * t / nt, nblocks * (t + 1) / nt);
}

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace detail

// Pass 2: particle i's force, the sum of its pair forces in list order,
// own pairs first, then those where it is the partner. Holds the list's
// arrays (valid until the next rebuild).
struct ForceGather {
  const std::uint32_t *start, *rstart, *rpair;
  const double* f;  // ForceScratch::pair_force

  template <int D>
  ForceGather(const PairList<D>& list, const ForceScratch& scratch)
      : start(list.start().data()), rstart(list.reverse_start().data()), rpair(list.reverse_pairs().data()),
        f(scratch.pair_force.data()) {}

  template <int D>
  [[gnu::always_inline]] void operator()(std::int64_t i, Vec<D>& force) const {
#if defined(__AVX2__)
    // Each pair's x y z in lanes 0..2 of one load (lane 3, the next pair's
    // x or the padding, is ignored): per component the same additions in the
    // same order as the scalar loop below.
    __m256d s = _mm256_setzero_pd();
    for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) s = _mm256_add_pd(s, _mm256_loadu_pd(f + 3 * q));
    for (std::uint32_t q = rstart[i]; q < rstart[i + 1]; ++q) s = _mm256_sub_pd(s, _mm256_loadu_pd(f + 3 * rpair[q]));
    alignas(32) double sum[4];
    _mm256_store_pd(sum, s);
#else
    double sum[3] = {0, 0, 0};
    for (std::uint32_t q = start[i]; q < start[i + 1]; ++q)
      for (int a = 0; a < 3; ++a) sum[a] += f[3 * q + a];
    for (std::uint32_t q = rstart[i]; q < rstart[i + 1]; ++q)
      for (int a = 0; a < 3; ++a) sum[a] -= f[3 * rpair[q] + a];
#endif
    for (int a = 0; a < D; ++a) force[a] = sum[a];
  }
};

// The force evaluation's share of one thread of `team`; every thread of the
// team calls it. Pass 1 computes every stored pair's force
// (pair_kernel.hpp), whole blocks a thread, with with_sums the blocks'
// contact sums; pass 2 sums them per particle (ForceGather). Both split the
// work by the threads' measured speeds (balance.hpp). follow_up(i)
// runs as soon as particle i's force is final. It ends without a barrier:
// one must follow before anyone reads other threads' forces or the sums.
template <int D, class Law, class FollowUp>
void forces_in_team(const Team& team, Particles<D>& p, const Box<D>& box, PairList<D>& list, const Law& law,
                    double gammadot, const FollowUp& follow_up, bool records_packed, bool with_sums) {
  ForceScratch& scratch = list.force_scratch();
  const std::int64_t n = std::int64_t(p.size());
  auto& records = scratch.records_for<Law>();
  if (records.size() != std::size_t(n)) {  // first use: every thread read the size before anyone changes it
    team.barrier();
    if (team.leader()) records.resize(std::size_t(n));
    team.barrier();
  }
  if (!records_packed) {
    for_each_in_share(team, n, [&](std::int64_t i) { pack_particle(p, i, records[i]); });
    team.barrier();
  }
  const PairKernelInput in{scratch.particles.data(), list.entries().data(), list.first_members().data(), 0,
                           std::int64_t(list.pair_count()), box.L, box.offset, gammadot, scratch.positions.data()};
  const PairForces out{scratch.pair_force.data()};
  const auto pairs_start = std::chrono::steady_clock::now();
  const auto blocks = scratch.pair_shares.begin_pass(team, detail::pair_blocks(in.end));
  if (with_sums) detail::block_pairs<D, true>(law, in, out, scratch.block_sums.data(), blocks.begin, blocks.end);
  else detail::block_pairs<D, false>(law, in, out, nullptr, blocks.begin, blocks.end);
  scratch.pair_shares.end_pass(team, blocks, detail::seconds_since(pairs_start));
  team.barrier();
  Vec<D>* f = p.force.data();
  const ForceGather gather(list, scratch);
  const auto gather_start = std::chrono::steady_clock::now();
  const auto mine = scratch.gather_shares.begin_pass(team, n);
  for (std::int64_t i = mine.begin; i < mine.end; ++i) {
    gather(i, f[i]);
    follow_up(i);
  }
  scratch.gather_shares.end_pass(team, mine, detail::seconds_since(gather_start));
}

// The contact sums of the last force pass with sums, block by block in order.
template <int D>
ContactSums<D> block_sums_total(const ForceScratch& scratch) {
  ContactSums<D> sums;
  for (const PairSums& b : scratch.block_sums) sums.add(b);
  return sums;
}

// Forces on every particle from contact law `law` (SpringDashpot or
// Harmonic) at shear rate gammadot (which enters the dashpot's relative
// velocity), by forces_in_team on a team of its own. follow_up(i) runs as
// soon as particle i's force is final (the integrator's half kick).
// records_packed says the caller already packed the records of the current
// positions and velocities (checked in debug builds). With `sums`, the
// contact sums of this evaluation are written there, from the velocities
// the forces were made of.
template <int D, class Law, class FollowUp = NoFollowUp>
void compute_forces(Particles<D>& p, const Box<D>& box, PairList<D>& list, const Law& law, double gammadot,
                    FollowUp&& follow_up = {}, bool records_packed = false, ContactSums<D>* sums = nullptr) {
#ifndef NDEBUG
  if (records_packed && !detail::records_match<Law>(p, list.force_scratch()))
    throw std::logic_error("compute_forces: the packed records are stale (records_packed was passed wrongly)");
#endif
  run_team([&](const Team& team) {
    forces_in_team(team, p, box, list, law, gammadot, follow_up, records_packed, sums != nullptr);
  });
  if (sums) *sums = block_sums_total<D>(list.force_scratch());
}

// The harmonic energy U = sum k zeta^2 / 2 and the forces -grad U of the
// positions alone (velocities ignored), with the virial: what a minimiser
// evaluates. No allocation; thread-count invariant like compute_forces.
template <int D, class Law = Harmonic>
ContactSums<D> energy_and_forces(Particles<D>& p, const Box<D>& box, PairList<D>& list, const Law& law) {
  static_assert(!Law::uses_velocity, "energy_and_forces is for the velocity-free law");
  ContactSums<D> sums;
  compute_forces(p, box, list, law, 0.0, NoFollowUp{}, false, &sums);
  return sums;
}

// Energy, virials and contacts of the current state (velocities as they are
// now), leaving the particles' forces and the list's work arrays untouched.
template <int D, class Law>
ContactSums<D> contact_sums(const Particles<D>& p, const Box<D>& box, const PairList<D>& list, const Law& law,
                            double gammadot) {
  const std::int64_t npairs = std::int64_t(list.pair_count());
  ForceScratch scratch;
  auto& records = scratch.records_for<Law>();
  records.resize(p.size());
  scratch.resize(p.size(), list.pair_count());
  for (std::size_t i = 0; i < p.size(); ++i) pack_particle(p, std::int64_t(i), records[i]);
  const PairKernelInput in{scratch.particles.data(), list.entries().data(), list.first_members().data(), 0, npairs,
                           box.L, box.offset, gammadot, scratch.positions.data()};
  const PairForces out{scratch.pair_force.data()};
  run_team([&](const Team& team) {
    detail::thread_pairs<D, true>(law, in, out, scratch.block_sums.data(), team.rank(), team.size());
  });
  return block_sums_total<D>(scratch);
}

// in_contact[q] = 1 when stored pair q touches (zeta > 0), from the
// positions; the pair geometry is the kernel's. For the rattler analysis.
template <int D>
void contact_flags(const Particles<D>& p, const Box<D>& box, const PairList<D>& list, std::vector<std::uint8_t>& in_contact) {
  const std::int64_t n = std::int64_t(p.size());
  std::vector<PackedParticle> packed(p.size());
  for (std::int64_t i = 0; i < n; ++i) pack_particle(p, i, packed[i]);
  const std::int64_t npairs = std::int64_t(list.pair_count());
  const PairKernelInput in{packed.data(), list.entries().data(), list.first_members().data(), 0, npairs,
                           box.L, box.offset, 0.0};
  in_contact.assign(list.pair_count(), 0);
#pragma omp parallel for schedule(static)
  for (std::int64_t q = 0; q < npairs; ++q) {
    const PackedParticle *a, *b;
    in_contact[q] = stored_pair<D>(in, in.particles, q, a, b).zeta > 0;
  }
}

}  // namespace granflow
