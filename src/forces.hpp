// Force evaluation: positions and velocities in, forces out, and on request
// the contact sums of the same pass (energy, virials, contacts); no
// integrator inside, so MD and the minimisers share it.
//
// Determinism. A law with velocities (MD): the force on particle i is one
// sum in stored-pair order, from zero: minus the forces of the pairs (j, i),
// j < i, then plus those of its own pairs (i, j). A thread owns a contiguous
// range of particles: it adds its own pairs' forces straight into both
// members when the partner is its own too, and before that recomputes the
// pairs reaching into its range from below (whose first member another
// thread owns), so no thread writes another's forces and no per-pair buffer
// is kept. A velocity-free law (the minimisers'), whose pair force is too
// cheap to carry that scalar pass: each pair's force goes to a per-pair
// buffer, and after a barrier the force on i is summed over its own pairs,
// then minus those where it is the partner. The contact sums are added per
// fixed block of particles, blocks in order. No order depends on the thread
// count, and asking for the sums changes no force.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>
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
  double elastic_force = 0;  // sum over contacts of the spring force (k zeta for the linear law)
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

// The pair kernel's record of a particle at x with velocity u and radius a.
template <int D>
inline void pack_record(const Vec<D>& x, const Vec<D>& u, double a, PackedParticle& r) {
  r.x = x[0];
  r.y = x[1];
  r.z = D == 3 ? x[D - 1] : 0.0;
  r.radius = a;
  r.vx = u[0];
  r.vy = u[1];
  r.vz = D == 3 ? u[D - 1] : 0.0;
  r.unused = 0.0;
}

// Writes particle i's record for the pair kernel.
template <int D>
inline void pack_particle(const Particles<D>& p, std::int64_t i, PackedParticle& r) {
  pack_record<D>(p.position[i], p.velocity[i], p.radius[i], r);
}

// The 32-byte record of a law without velocities.
template <int D>
inline void pack_particle(const Particles<D>& p, std::int64_t i, PackedPosition& r) {
  r.x = p.position[i][0];
  r.y = p.position[i][1];
  r.z = D == 3 ? p.position[i][D - 1] : 0.0;
  r.radius = p.radius[i];
}

struct NoFollowUp {
  void operator()(std::int64_t) const {}
};

namespace detail {

// The first touch of a particle's record and force comes as a partner, about
// forward_reach() particles ahead of the particle being computed. Those
// touches are scattered, so the hardware prefetcher misses them and, once
// the records outgrow the caches (N >~ 1e5), each one waits for memory; the
// force pass asks for them this many reaches ahead, one particle's as each
// particle's pairs begin (a burst of a block's 64 at once stalled on the
// outstanding misses). Forces only up to `hi`: they are written, and the
// lines past it are another thread's. Measured at N = 262144, one thread:
// leads of 1.05 to 1.6 reaches were equally good, 0.8 was 34% slower
// (bench/RESULTS.md).
constexpr double kPrefetchLead = 1.25;
// Below this many bytes of records (a core's L2 here) they stay in cache and
// the hints are only cost: none are issued.
constexpr std::size_t kPrefetchFromBytes = std::size_t(1) << 20;

// GCC 12 deleted loops of __builtin_prefetch here (C++ lets it
// assume a loop ends, and a prefetch is no observable effect), so on x86
// the hint is an asm statement it must keep.
inline void prefetch_line(const void* at) {
#if defined(__x86_64__)
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(at)));
#else
  __builtin_prefetch(at, 0, 3);
#endif
}

// The records law Law reads hold the particles' current state.
template <ContactLaw Law, int D>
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

// Resizes a work array of the list to `size` on its first use (or after a
// rebuild changed it): every thread reads the size before the leader
// changes it, and no one uses it before the change.
template <class Vector>
void resize_in_team(const Team& team, Vector& v, std::size_t size) {
  if (v.size() == size) return;
  team.barrier();
  if (team.leader()) v.resize(size);
  team.barrier();
}

inline std::int64_t particle_blocks(std::int64_t n) { return (n + kSumParticles - 1) / kSumParticles; }

// The kernel's input for the whole list, from the packed records.
template <int D>
PairKernelInput whole_list_input(ForceScratch& scratch, const PairList<D>& list, const Box<D>& box, double gammadot) {
  return {scratch.particles.data(),
          list.entries().data(),
          list.first_offsets().data(),
          0,
          std::int64_t(list.pair_count()),
          box.L,
          box.offset,
          gammadot,
          scratch.positions.data()};
}

// The stored pairs of particle block b: those whose first member is in it.
template <int D>
PairKernelInput block_input(PairKernelInput in, const PairList<D>& list, std::int64_t b) {
  const std::int64_t n = std::int64_t(list.start().size()) - 1;
  in.first_particle = std::min(n, b * kSumParticles);
  in.begin = list.start()[in.first_particle];
  in.end = list.start()[std::min(n, (b + 1) * kSumParticles)];
  return in;
}

// A particle's force, or a pair's, as x y and z (z unused in 2D) in two
// registers, read and written with plain 16- and 8-byte moves (a masked
// store would not forward to the next load of the same force).
#if defined(__AVX2__)
struct Triple {
  __m128d xy = _mm_setzero_pd(), z = _mm_setzero_pd();
};
template <int D>
[[gnu::always_inline]] inline Triple load_triple(const double* p) {
  return {_mm_loadu_pd(p), D == 3 ? _mm_load_sd(p + 2) : _mm_setzero_pd()};
}
template <int D>
[[gnu::always_inline]] inline void store_triple(double* p, Triple v) {
  _mm_storeu_pd(p, v.xy);
  if constexpr (D == 3) _mm_store_sd(p + 2, v.z);
}
[[gnu::always_inline]] inline Triple add(Triple a, Triple b) { return {_mm_add_pd(a.xy, b.xy), _mm_add_sd(a.z, b.z)}; }
[[gnu::always_inline]] inline Triple sub(Triple a, Triple b) { return {_mm_sub_pd(a.xy, b.xy), _mm_sub_sd(a.z, b.z)}; }
#else
struct Triple {
  double v[3] = {0, 0, 0};
};
template <int D>
inline Triple load_triple(const double* p) {
  return {{p[0], p[1], D == 3 ? p[2] : 0.0}};
}
template <int D>
inline void store_triple(double* p, Triple t) {
  for (int a = 0; a < D; ++a) p[a] = t.v[a];
}
inline Triple add(Triple a, Triple b) { return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2]}}; }
inline Triple sub(Triple a, Triple b) { return {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2]}}; }
#endif

// The pass's sink for the pairs of particles [lo, hi): each pair's force
// added to its first member and subtracted from its partner, unless the
// partner is above hi (its owner recomputes the pair). A particle's own
// pairs come in one run: its sum is held in registers through the run
// (the same additions in the same order as adding into memory pair by
// pair).
template <int D>
struct OwnedForces {
  static constexpr std::uint32_t kNone = ~std::uint32_t(0);
  double* f;  // the particles' forces, D doubles each
  const std::uint32_t* entry;
  std::uint32_t hi;
  // The record and force of particle i + lead are fetched as i's run starts
  // (kPrefetchLead), unless records is null.
  const void* records = nullptr;
  std::size_t record_bytes = 0;
  std::uint32_t lead = 0, n = 0;
  std::uint32_t current = kNone;  // the particle whose run this is
  Triple sum{};

  // Pair q, whose first member is i, with force fq on i.
  [[gnu::always_inline]] void operator()(std::int64_t q, std::uint32_t i, const double* fq) {
    const Triple v = load_triple<3>(fq);
    if (i != current) {  // its terms as partner are all in: they came from lower particles
      flush();
      current = i;
      sum = load(i);
      ahead(i);
    }
    sum = add(sum, v);
    const std::uint32_t j = PairEntry::index(entry[q]);
    if (j < hi) store(j, sub(load(j), v));
  }
  void flush() {
    if (current != kNone) store(current, sum);
    current = kNone;
  }

 private:
  [[gnu::always_inline]] void ahead(std::uint32_t i) const {
    if (!records) return;
    const std::uint32_t k = i + lead;
    if (k < n) prefetch_line(static_cast<const char*>(records) + std::size_t(k) * record_bytes);
    if (k < hi) prefetch_line(f + D * std::size_t(k));
  }
  [[gnu::always_inline]] Triple load(std::uint32_t i) const { return load_triple<D>(f + D * std::size_t(i)); }
  [[gnu::always_inline]] void store(std::uint32_t i, Triple v) const { store_triple<D>(f + D * std::size_t(i), v); }
};

// The first terms of the forces on particles [lo, hi): minus the forces of
// the pairs (i, j) with i below lo, particle by particle, each in pair
// order. Those pairs are listed (the long pairs into the range, then the
// pairs of the particles [lo - long_reach, lo) that reach it: for one j the
// first come from lower i than the second, and each in rising i), computed
// by the vector kernel and subtracted in the listed order, kFromBelowChunk
// at a time (so the lists are small beside the particles' arrays).
constexpr std::size_t kFromBelowChunk = 1024;

template <int D, ContactLaw Law>
void subtract_pairs_from_below(const Law& law, const PairKernelInput& in, const PairList<D>& list, Vec<D>* f,
                               std::int64_t lo, std::int64_t hi) {
  // Per thread, kept between calls.
  thread_local std::vector<std::uint32_t> entry, first, partner;
  thread_local std::vector<PairForce> force;
  entry.clear();
  first.clear();
  partner.clear();
  const auto subtract_listed = [&] {
    force.resize(entry.size());
    PairKernelInput listed = in;
    listed.entry = entry.data();
    listed.first = first.data();
    listed.begin = 0;
    listed.end = std::int64_t(entry.size());
    pair_forces_to<D, false>(law, listed, reinterpret_cast<double*>(force.data()));
    for (std::size_t k = 0; k < entry.size(); ++k) {
      const double fq[3] = {force[k].x, force[k].y, force[k].z};
      for (int a = 0; a < D; ++a) f[partner[k]][a] -= fq[a];
    }
    entry.clear();
    first.clear();
    partner.clear();
  };
  const auto list_pair = [&](std::uint32_t e, std::uint32_t i, std::uint32_t j) {
    entry.push_back(e);
    first.push_back(i);
    partner.push_back(j);
    if (entry.size() == kFromBelowChunk) subtract_listed();
  };
  const auto& long_pairs = list.long_pairs();
  auto at = std::lower_bound(long_pairs.begin(), long_pairs.end(), std::uint32_t(lo),
                             [](const auto& p, std::uint32_t j) { return p.partner < j; });
  for (; at != long_pairs.end() && at->partner < hi; ++at)
    if (at->first < lo) list_pair(at->entry, at->first, at->partner);
  const std::int64_t reach = list.long_reach();
  for (std::int64_t i = std::max<std::int64_t>(0, lo - reach); i < lo; ++i)
    for (std::uint32_t q = list.start()[i]; q < list.start()[i + 1]; ++q) {
      const std::uint32_t j = PairEntry::index(in.entry[q]);
      if (j >= lo && j < hi && j - i < reach) list_pair(in.entry[q], std::uint32_t(i), j);
    }
  subtract_listed();
}

// The velocity-free laws' pass 2: particle i's force from the per-pair
// buffer, its own pairs in order, then those where it is the partner.
template <int D>
[[gnu::always_inline]] inline void gather_force(const PairList<D>& list, const double* pair_force, std::int64_t i,
                                                Vec<D>& force) {
  const std::uint32_t *start = list.start().data(), *rstart = list.reverse_start().data();
  const std::uint32_t* rpair = list.reverse_pairs().data();
  static_assert(sizeof(Vec<D>) == D * sizeof(double), "forces are D packed doubles per particle");
#if defined(__AVX2__)
  // One aligned 4-double load a pair (x y z 0); per component the same
  // additions in the same order as the scalar loop below.
  __m256d s = _mm256_setzero_pd();
  for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) s = _mm256_add_pd(s, _mm256_load_pd(pair_force + 4 * q));
  for (std::uint32_t q = rstart[i]; q < rstart[i + 1]; ++q)
    s = _mm256_sub_pd(s, _mm256_load_pd(pair_force + 4 * rpair[q]));
  store_triple<D>(reinterpret_cast<double*>(&force), Triple{_mm256_castpd256_pd128(s), _mm256_extractf128_pd(s, 1)});
#else
  Triple sum{};
  for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) sum = add(sum, load_triple<3>(pair_force + 4 * q));
  for (std::uint32_t q = rstart[i]; q < rstart[i + 1]; ++q) sum = sub(sum, load_triple<3>(pair_force + 4 * rpair[q]));
  store_triple<D>(reinterpret_cast<double*>(&force), sum);
#endif
}

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace detail

// forces_in_team's form for a velocity-free law (see the top): pass 1 the
// pair forces of whole blocks of particles into the per-pair buffer, with
// with_sums the blocks' sums; a barrier; pass 2 the gather. Each pass is
// split by the threads' measured speeds.
template <int D, ContactLaw Law, class FollowUp>
void two_pass_forces(const Team& team, Particles<D>& p, PairList<D>& list, const Law& law, const PairKernelInput& in,
                     const FollowUp& follow_up, bool with_sums) {
  ForceScratch& scratch = list.force_scratch();
  const std::int64_t n = std::int64_t(p.size());
  if (!list.has_reverse()) {  // as resize_in_team: all read it before the leader builds
    team.barrier();
    if (team.leader()) list.build_reverse();
    team.barrier();
  }
  detail::resize_in_team(team, scratch.pair_force, std::size_t(in.end));
  static_assert(sizeof(PairForce) == 4 * sizeof(double));
  double* buffer = reinterpret_cast<double*>(scratch.pair_force.data());
  const auto pairs_start = std::chrono::steady_clock::now();
  const auto blocks = scratch.shares.begin_pass(team, detail::particle_blocks(n));
  for (std::int64_t b = blocks.begin; b < blocks.end; ++b) {
    const PairKernelInput part = detail::block_input(in, list, b);
    if (with_sums)
      pair_forces_to<D, true>(law, part, buffer, &scratch.block_sums[b]);
    else
      pair_forces_to<D, false>(law, part, buffer);
  }
  scratch.shares.end_pass(team, blocks, detail::seconds_since(pairs_start));
  team.barrier();
  const auto gather_start = std::chrono::steady_clock::now();
  const auto mine = scratch.gather_shares.begin_pass(team, n);
  for (std::int64_t i = mine.begin; i < mine.end; ++i) {
    detail::gather_force(list, buffer, i, p.force[i]);
    follow_up(i);
  }
  scratch.gather_shares.end_pass(team, mine, detail::seconds_since(gather_start));
}

// The force evaluation's share of one thread of `team`; every thread of the
// team calls it. The thread takes whole blocks of particles (a split that
// follows the threads' measured speeds, balance.hpp), zeroes their forces,
// subtracts the pairs reaching in from below, then runs the pair kernel
// (pair_kernel.hpp) over its particles' pairs, with with_sums the blocks'
// contact sums. follow_up(i) runs on each of its particles once the forces
// are final: after each block. It ends without a barrier: one must follow
// before anyone reads other threads' forces or the sums.
template <int D, ContactLaw Law, class FollowUp>
void forces_in_team(const Team& team, Particles<D>& p, const Box<D>& box, PairList<D>& list, const Law& law,
                    double gammadot, const FollowUp& follow_up, bool records_packed, bool with_sums) {
  ForceScratch& scratch = list.force_scratch();
  const std::int64_t n = std::int64_t(p.size());
  auto& records = scratch.records_for<Law>();
  detail::resize_in_team(team, records, std::size_t(n));
#ifndef NDEBUG
  if (records_packed && team.leader() && !detail::records_match<Law>(p, scratch))
    throw std::logic_error("forces_in_team: the packed records are stale (records_packed was passed wrongly)");
#endif
  if (!records_packed) {
    for_each_in_share(team, n, [&](std::int64_t i) { pack_particle(p, i, records[i]); });
    team.barrier();
  }
  const PairKernelInput in = detail::whole_list_input(scratch, list, box, gammadot);
  if constexpr (!Law::uses_velocity) {
    two_pass_forces(team, p, list, law, in, follow_up, with_sums);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  const auto blocks = scratch.shares.begin_pass(team, detail::particle_blocks(n));
  const std::int64_t lo = std::min(n, blocks.begin * kSumParticles), hi = std::min(n, blocks.end * kSumParticles);
  Vec<D>* f = p.force.data();
  for (std::int64_t i = lo; i < hi; ++i) f[i] = Vec<D>{};
  if (lo > 0) detail::subtract_pairs_from_below(law, in, list, f, lo, hi);
  static_assert(sizeof(Vec<D>) == D * sizeof(double), "forces are D packed doubles per particle");
  const std::int64_t lead = std::int64_t(detail::kPrefetchLead * double(list.forward_reach()));
  detail::OwnedForces<D> sink{reinterpret_cast<double*>(f),
                              in.entry,
                              std::uint32_t(hi),
                              n * sizeof(records[0]) > detail::kPrefetchFromBytes ? records.data() : nullptr,
                              sizeof(records[0]),
                              std::uint32_t(lead),
                              std::uint32_t(n)};
  for (std::int64_t b = blocks.begin; b < blocks.end; ++b) {
    const PairKernelInput part = detail::block_input(in, list, b);
    if (with_sums)
      sink = pair_forces<D, true>(law, part, sink, &scratch.block_sums[b]);
    else
      sink = pair_forces<D, false>(law, part, sink);
    // The block's forces are final (its own pairs and all that reach it from
    // below are in): its follow-up runs now, while they are in cache.
    sink.flush();
    for (std::int64_t i = b * kSumParticles; i < std::min(hi, (b + 1) * kSumParticles); ++i) follow_up(i);
  }
  scratch.shares.end_pass(team, blocks, detail::seconds_since(start));
}

// The particles [begin, end) this thread will own in the team's next
// forces_in_team pass (its split is decided before the pass, from the last
// one's times). A loop that writes what the pass then reads (the MD drift)
// takes the same range, so those lines stay in the core that reads them.
template <int D>
std::pair<std::int64_t, std::int64_t> next_force_share(const Team& team, PairList<D>& list, std::int64_t n) {
  const auto blocks = list.force_scratch().shares.begin_pass(team, detail::particle_blocks(n));
  return {std::min(n, blocks.begin * kSumParticles), std::min(n, blocks.end * kSumParticles)};
}

// The contact sums of the last force pass with sums, block by block in order.
template <int D>
ContactSums<D> block_sums_total(const ForceScratch& scratch) {
  ContactSums<D> sums;
  for (const PairSums& b : scratch.block_sums) sums.add(b);
  return sums;
}

// Forces on every particle from contact law `law` (any ContactLaw:
// SpringDashpot, HertzSpringDashpot, Harmonic, Hertz, ...) at shear rate gammadot (which enters the dashpot's relative
// velocity), by forces_in_team on a team of its own. follow_up(i) runs as
// soon as particle i's force is final (the integrator's half kick).
// records_packed says the caller already packed the records of the current
// positions and velocities (forces_in_team checks it in debug builds). With
// `sums`, the contact sums of this evaluation are written there, from the
// velocities the forces were made of.
template <int D, ContactLaw Law, class FollowUp = NoFollowUp>
void compute_forces(Particles<D>& p, const Box<D>& box, PairList<D>& list, const Law& law, double gammadot,
                    FollowUp&& follow_up = {}, bool records_packed = false, ContactSums<D>* sums = nullptr) {
  run_team([&](const Team& team) {
    forces_in_team(team, p, box, list, law, gammadot, follow_up, records_packed, sums != nullptr);
  });
  if (sums) *sums = block_sums_total<D>(list.force_scratch());
}

// The energy U of a velocity-free law (Harmonic: sum k zeta^2 / 2; Hertz)
// and the forces -grad U of the positions alone (velocities ignored), with
// the virial: what a minimiser evaluates. No allocation; thread-count invariant like compute_forces.
template <int D, ContactLaw Law = Harmonic>
ContactSums<D> energy_and_forces(Particles<D>& p, const Box<D>& box, PairList<D>& list, const Law& law) {
  static_assert(!Law::uses_velocity, "energy_and_forces is for the velocity-free law");
  ContactSums<D> sums;
  compute_forces(p, box, list, law, 0.0, NoFollowUp{}, false, &sums);
  return sums;
}

// Energy, virials and contacts of the current state (velocities as they are
// now), leaving the particles' forces and the list's work arrays untouched.
template <int D, ContactLaw Law>
ContactSums<D> contact_sums(const Particles<D>& p, const Box<D>& box, const PairList<D>& list, const Law& law,
                            double gammadot) {
  ForceScratch scratch;
  auto& records = scratch.records_for<Law>();
  records.resize(p.size());
  scratch.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) pack_particle(p, std::int64_t(i), records[i]);
  const PairKernelInput in = detail::whole_list_input(scratch, list, box, gammadot);
  const auto ignore_force = [](std::int64_t, std::uint32_t, const double*) {};
  run_team([&](const Team& team) {
    const auto [first, last] = team.share(detail::particle_blocks(std::int64_t(p.size())));
    for (std::int64_t b = first; b < last; ++b)
      pair_forces<D, true>(law, detail::block_input(in, list, b), ignore_force, &scratch.block_sums[b]);
  });
  return block_sums_total<D>(scratch);
}

// in_contact[q] = 1 when stored pair q touches (zeta > 0), from the
// positions; the pair geometry is the kernel's (record_pair), of records
// packed pair by pair rather than an array of them (peak memory: this runs
// beside a frame's output). For the rattler analysis.
template <int D>
void contact_flags(const Particles<D>& p, const Box<D>& box, const PairList<D>& list,
                   std::vector<std::uint8_t>& in_contact) {
  const std::int64_t n = std::int64_t(p.size());
  const std::uint32_t* start = list.start().data();
  const std::uint32_t* entry = list.entries().data();
  in_contact.assign(list.pair_count(), 0);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    PackedPosition a, b;
    pack_particle(p, i, a);
    for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
      pack_particle(p, PairEntry::index(entry[q]), b);
      in_contact[q] = record_pair<D>(a, b, PairEntry::code(entry[q]), box.L, box.offset).zeta > 0;
    }
  }
}

}  // namespace granflow
