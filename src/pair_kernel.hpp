// The innermost loop: the contact force of every stored pair, written to a
// per-pair array (x y z of each pair in turn), and on request the pair sums
// of a sampled step (energy, spring and dashpot virials, contacts) in the
// same pass. Each particle's position, radius and velocity are packed into
// one 64-byte record (position and radius into 32 bytes for a law without
// velocities), so a SIMD build loads one record per particle and transposes
// 8 (AVX-512) or 4 (AVX2) of them into lanes instead of gathering. The
// scalar loop is the reference and the fallback; all evaluate the law of
// contact.hpp.
//
// Pair sums are made per block of kSumPairs consecutive stored pairs, and a
// thread always takes whole blocks: the block sums, and their total added in
// block order, do not depend on the thread count.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "contact.hpp"
#include "neighbours.hpp"
#include "pair_kernel_types.hpp"
#include "record_lanes.hpp"
#include "simd.hpp"

namespace granflow {

struct PairKernelInput {
  const PackedParticle* particles;  // the records of a law with velocities
  const std::uint32_t* entry;  // packed partner + image code
  const std::uint32_t* first;  // first member of each pair
  std::int64_t begin, end;     // pair range
  double L, offset;            // lattice: shift = (n0 L + n1 offset, n1 L, n2 L)
  double gammadot;
  const PackedPosition* positions = nullptr;  // the records of a velocity-free law
};

// The records law `Law` reads.
template <class Law>
const auto* records_of(const PairKernelInput& in) {
  if constexpr (Law::uses_velocity) return in.particles;
  else return in.positions;
}

// Force on the first member of pair q at f[3q .. 3q + 2] (ForceScratch).
struct PairForces {
  double* f;
};

template <class T>
struct SumLanes {
  T energy{0.0}, elastic_force{0.0}, contacts{0.0};
  std::array<T, kSymmetric> elastic, damping;
  SumLanes() { elastic.fill(T(0.0)); damping.fill(T(0.0)); }
};

template <class Law, class T>
[[gnu::always_inline]] inline void accumulate_contact(SumLanes<T>& s, const Law& law, const PairGeometry<T>& g, T vn) {
  const T el = where_touching(g.zeta, law.elastic_over_r(g));
  const T dm = where_touching(g.zeta, law.damping_over_r(g, vn));
  if constexpr (Law::virials) {
    const std::array<T, kSymmetric> rr{g.dx * g.dx, g.dy * g.dy, g.dz * g.dz, g.dx * g.dy, g.dx * g.dz, g.dy * g.dz};
    for (int k = 0; k < kSymmetric; ++k) {
      s.elastic[k] += rr[k] * el;
      if constexpr (Law::uses_velocity) s.damping[k] += rr[k] * dm;
    }
  }
  s.energy += where_touching(g.zeta, law.energy(g.zeta));
  s.elastic_force += el * g.r;
  s.contacts += where_touching(g.zeta, T(1.0));
}

inline PairSums reduce_lanes(const SumLanes<double>& s) {
  PairSums out;
  out.energy = s.energy;
  out.elastic_force = s.elastic_force;
  out.contacts = std::int64_t(s.contacts);
  out.virial_elastic = s.elastic;
  out.virial_damping = s.damping;
  return out;
}

// Geometry of stored pair q from the records (PackedParticle or
// PackedPosition); a, b receive them.
template <int D, class Record>
[[gnu::always_inline]] inline PairGeometry<double> stored_pair(const PairKernelInput& in, const Record* records,
                                                               std::int64_t q, const Record*& a, const Record*& b) {
  const std::uint32_t e = in.entry[q];
  a = &records[in.first[q]];
  b = &records[PairEntry::index(e)];
  const int code = PairEntry::code(e);
  const double n0 = PairEntry::image(code, 0), n1 = PairEntry::image(code, 1);
  const double dx = a->x - b->x - (n0 * in.L + n1 * in.offset);
  const double dy = a->y - b->y - n1 * in.L;
  const double dz = D == 3 ? a->z - b->z - PairEntry::image(code, 2) * in.L : 0.0;
  return pair_geometry(dx, dy, dz, a->radius + b->radius);
}

// Pairs [begin, end); with sums, begin is a multiple of kSumPairs and block
// q / kSumPairs gets its sums in sums[q / kSumPairs].
template <int D, bool kSums, class Law>
inline void pair_forces_scalar(const Law& law, const PairKernelInput& in, const PairForces& out, std::int64_t begin,
                               std::int64_t end, PairSums* sums = nullptr) {
  for (std::int64_t b0 = begin; b0 < end;) {
    const std::int64_t b1 = std::min(end, (b0 / kSumPairs + 1) * kSumPairs);
    SumLanes<double> acc;
    const auto* records = records_of<Law>(in);
    for (std::int64_t q = b0; q < b1; ++q) {
      const std::remove_cvref_t<decltype(*records)>*a, *b;
      const PairGeometry<double> g = stored_pair<D>(in, records, q, a, b);
      double vn = 0.0;
      if constexpr (Law::uses_velocity) vn = normal_velocity(g, a->vx - b->vx, a->vy - b->vy, a->vz - b->vz, in.gammadot);
      const double fmag = where_touching(g.zeta, law.force_over_r(g, vn));
      out.f[3 * q] = g.dx * fmag;
      out.f[3 * q + 1] = g.dy * fmag;
      out.f[3 * q + 2] = g.dz * fmag;
      if constexpr (kSums) accumulate_contact(acc, law, g, vn);
    }
    if constexpr (kSums) sums[b0 / kSumPairs] = reduce_lanes(acc);
    b0 = b1;
  }
}

// The SIMD path this build compiles: the widest the target has.
#if defined(__AVX512F__)
using KernelLanes = simd::V8;
inline constexpr const char* kKernelPath = "avx512";
#elif defined(__AVX2__)
using KernelLanes = simd::V4;
inline constexpr const char* kKernelPath = "avx2";
#else
inline constexpr const char* kKernelPath = "scalar";
#endif

#if defined(__AVX512F__) || defined(__AVX2__)
namespace simd {

template <class V>
inline PairSums reduce_lanes(const SumLanes<V>& s) {
  PairSums out;
  out.energy = lane_sum(s.energy);
  out.elastic_force = lane_sum(s.elastic_force);
  out.contacts = std::int64_t(lane_sum(s.contacts));
  for (int k = 0; k < kSymmetric; ++k) {
    out.virial_elastic[k] = lane_sum(s.elastic[k]);
    out.virial_damping[k] = lane_sum(s.damping[k]);
  }
  return out;
}

// Pairs q0 .. q0 + lanes - 1, one per lane of V (V8 or V4).
template <int D, bool kSums, class Law, class V>
[[gnu::always_inline]] inline void pair_forces_block(const Law& law, const PairKernelInput& in, const PairForces& out,
                                                     std::int64_t q0, int lanes, SumLanes<V>& acc) {
  constexpr int W = V::kLanes;
  const std::uint32_t* e = in.entry + q0;
  const std::uint32_t* first = in.first + q0;
  alignas(64) std::uint32_t e_tail[W], first_tail[W];
  if (lanes < W) {  // idle lanes repeat a valid pair
    for (int k = 0; k < W; ++k) {
      e_tail[k] = e[k < lanes ? k : 0];
      first_tail[k] = first[k < lanes ? k : 0];
    }
    e = e_tail;
    first = first_tail;
  }
  const auto* records = records_of<Law>(in);
  using Record = std::remove_cvref_t<decltype(*records)>;
  const Record* ri[W];
  const Record* rj[W];
  for (int k = 0; k < W; ++k) {
    ri[k] = &records[first[k]];
    rj[k] = &records[PairEntry::index(e[k])];
  }
  // The image n_a of each lane: its 2-bit field holds n_a + 1.
  const V one(1.0);
  const V n0 = two_bit_field<PairEntry::kCodeShift>(e, one) - one;
  const V n1 = two_bit_field<PairEntry::kCodeShift + 2>(e, one) - one;
  const V n2 = two_bit_field<PairEntry::kCodeShift + 4>(e, one) - one;
  V ci[7], cj[7];
  transpose_records(ri, ci);
  transpose_records(rj, cj);
  const V L(in.L), off(in.offset);
  const V dx = (ci[0] - cj[0]) - (n0 * L + n1 * off);
  const V dy = (ci[1] - cj[1]) - n1 * L;
  const V dz = D == 3 ? (ci[2] - cj[2]) - n2 * L : V(0.0);
  // Idle lanes get no overlap, so they add nothing to the sums.
  const V contact_distance = first_lanes(lanes, ci[3] + cj[3], V(-1.0));
  const PairGeometry<V> g = pair_geometry(dx, dy, dz, contact_distance);
  V vn(0.0);
  if constexpr (Law::uses_velocity) vn = normal_velocity(g, ci[4] - cj[4], ci[5] - cj[5], ci[6] - cj[6], V(in.gammadot));
  const V fmag = where_touching(g.zeta, law.force_over_r(g, vn));
  store_interleaved3(out.f + 3 * q0, lanes, dx * fmag, dy * fmag, dz * fmag);
  if constexpr (kSums) accumulate_contact(acc, law, g, vn);
}

}  // namespace simd
#endif

// Forces (and with kSums the block sums) of the pairs [in.begin, in.end),
// by the SIMD path of this build, else the scalar loop.
template <int D, bool kSums, class Law>
inline void pair_forces(const Law& law, const PairKernelInput& in, const PairForces& out, PairSums* sums = nullptr) {
#if defined(__AVX512F__) || defined(__AVX2__)
  constexpr int W = KernelLanes::kLanes;
  for (std::int64_t b0 = in.begin; b0 < in.end;) {
    const std::int64_t b1 = std::min(in.end, (b0 / kSumPairs + 1) * kSumPairs);
    SumLanes<KernelLanes> acc;
    for (std::int64_t q = b0; q < b1; q += W)
      simd::pair_forces_block<D, kSums>(law, in, out, q, int(std::min<std::int64_t>(W, b1 - q)), acc);
    if constexpr (kSums) sums[b0 / kSumPairs] = simd::reduce_lanes(acc);
    b0 = b1;
  }
#else
  pair_forces_scalar<D, kSums>(law, in, out, in.begin, in.end, sums);
#endif
}

}  // namespace granflow
