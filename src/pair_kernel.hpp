// The innermost loop: the contact force of every stored pair of a range,
// handed in pair order to a sink (forces.hpp's sums into the particles'
// forces), and on request the pair sums of a sampled step (energy, spring
// and dashpot virials, contacts) in the same pass. Each particle's position,
// radius and velocity are packed into one 64-byte record (position and
// radius into 32 bytes for a law without velocities), so a SIMD build loads
// one record per particle and transposes 8 (AVX-512) or 4 (AVX2) of them
// into lanes instead of gathering. The scalar loop is the reference and the
// fallback; all evaluate a ContactLaw of contact.hpp (a template parameter:
// each law gets its own loops, no branch per pair), and every path gives a
// pair the same force bits.
//
// One call makes one sum over its whole range, added in lanes and then
// across them in a fixed order; the caller picks the ranges (forces.hpp:
// the pairs of kSumParticles particles), so the sums do not depend on the
// thread count.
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
  const std::uint32_t* entry;       // packed partner + image code
  // Each pair's first member less first_particle (PairList::first_offsets:
  // the range's first members lie in one block of kSumParticles particles).
  const std::uint8_t* first_offset;
  std::int64_t begin, end;  // pair range
  double L, offset;         // lattice: shift = (n0 L + n1 offset, n1 L, n2 L)
  double gammadot;
  const PackedPosition* positions = nullptr;  // the records of a velocity-free law
  std::int64_t first_particle = 0;            // the first particle of the range's block
  // Pairs listed out of the list's order (forces.hpp's pairs from below)
  // name their first members here instead.
  const std::uint32_t* first = nullptr;
};

// The first member of pair q of the input's range.
[[gnu::always_inline]] inline std::uint32_t first_member(const PairKernelInput& in, std::int64_t q) {
  return in.first ? in.first[q] : std::uint32_t(in.first_particle + in.first_offset[q]);
}

// Those of pairs [q0, q1) into out.
inline void first_members(const PairKernelInput& in, std::int64_t q0, std::int64_t q1, std::uint32_t* out) {
  if (in.first)
    std::copy(in.first + q0, in.first + q1, out);
  else
    for (std::int64_t q = q0; q < q1; ++q) out[q - q0] = std::uint32_t(in.first_particle + in.first_offset[q]);
}

// The records law `Law` reads.
template <ContactLaw Law>
const auto* records_of(const PairKernelInput& in) {
  if constexpr (Law::uses_velocity)
    return in.particles;
  else
    return in.positions;
}

template <class T>
struct SumLanes {
  T energy{0.0}, elastic_force{0.0}, contacts{0.0};
  std::array<T, kSymmetric> elastic, damping;
  SumLanes() {
    elastic.fill(T(0.0));
    damping.fill(T(0.0));
  }
};

template <ContactLaw Law, class T>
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
  s.energy += where_touching(g.zeta, law.energy(g));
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

// Geometry of the pair (a, b) of records seen through image `code` of a
// lattice of side L and offset `offset`.
template <int D, class Record>
[[gnu::always_inline]] inline PairGeometry<double> record_pair(const Record& a, const Record& b, int code, double L,
                                                               double offset) {
  const double n0 = PairEntry::image(code, 0), n1 = PairEntry::image(code, 1);
  const double dx = a.x - b.x - (n0 * L + n1 * offset);
  const double dy = a.y - b.y - n1 * L;
  const double dz = D == 3 ? a.z - b.z - PairEntry::image(code, 2) * L : 0.0;
  return pair_geometry(dx, dy, dz, a.radius + b.radius, a.radius, b.radius);
}

// Geometry of stored pair q, whose first member is i, from the records
// (PackedParticle or PackedPosition); a, b receive them.
template <int D, class Record>
[[gnu::always_inline]] inline PairGeometry<double> stored_pair(const PairKernelInput& in, const Record* records,
                                                               std::uint32_t i, std::int64_t q, const Record*& a,
                                                               const Record*& b) {
  const std::uint32_t e = in.entry[q];
  a = &records[i];
  b = &records[PairEntry::index(e)];
  return record_pair<D>(*a, *b, PairEntry::code(e), in.L, in.offset);
}

// Pairs [in.begin, in.end): sink(q, i, f) for each in order, i its first
// member, f pointing to fx fy fz 0 (32-byte aligned; z = 0 in 2D), and
// with kSums their sum in *sum.
template <int D, bool kSums, ContactLaw Law, class Sink>
inline void pair_forces_scalar(const Law& law, const PairKernelInput& in, Sink&& sink, PairSums* sum = nullptr) {
  SumLanes<double> acc;
  const auto* records = records_of<Law>(in);
  for (std::int64_t q = in.begin; q < in.end; ++q) {
    const std::remove_cvref_t<decltype(*records)>*a, *b;
    const std::uint32_t i = first_member(in, q);
    const PairGeometry<double> g = stored_pair<D>(in, records, i, q, a, b);
    double vn = 0.0;
    if constexpr (Law::uses_velocity) vn = normal_velocity(g, a->vx - b->vx, a->vy - b->vy, a->vz - b->vz, in.gammadot);
    const double fmag = where_touching(g.zeta, law.force_over_r(g, vn));
    alignas(32) const double xyz[4] = {g.dx * fmag, g.dy * fmag, g.dz * fmag, 0.0};
    sink(q, i, xyz);
    if constexpr (kSums) accumulate_contact(acc, law, g, vn);
  }
  if constexpr (kSums) *sum = reduce_lanes(acc);
}

// The SIMD loops work in stages of this many pairs (a multiple of every
// lane count): first the vector loop alone (its chunks overlap in the
// core), then the sink over the stage's forces, which stay in L1.
constexpr std::int64_t kStage = 256;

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

// Pairs q0 .. q0 + lanes - 1, one per lane of V (V8 or V4), with first
// members first[0 .. lanes - 1]. Their forces go to xyz[4k .. 4k + 3] for
// lane k (fx fy fz 0).
template <int D, bool kSums, ContactLaw Law, class V>
[[gnu::always_inline]] inline void pair_forces_block(const Law& law, const PairKernelInput& in,
                                                     const std::uint32_t* first, double* xyz, std::int64_t q0,
                                                     int lanes, SumLanes<V>& acc) {
  constexpr int W = V::kLanes;
  const std::uint32_t* e = in.entry + q0;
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
  const PairGeometry<V> g = pair_geometry(dx, dy, dz, contact_distance, ci[3], cj[3]);
  V vn(0.0);
  if constexpr (Law::uses_velocity)
    vn = normal_velocity(g, ci[4] - cj[4], ci[5] - cj[5], ci[6] - cj[6], V(in.gammadot));
  const V fmag = where_touching(g.zeta, law.force_over_r(g, vn));
  interleave4(xyz, dx * fmag, dy * fmag, dz * fmag);
  if constexpr (kSums) accumulate_contact(acc, law, g, vn);
}

}  // namespace simd
#endif

// Forces (and with kSums their sum) of the pairs [in.begin, in.end), by
// the SIMD path of this build, else the scalar loop. The sink is taken and
// returned by value, so its state can live in registers through the loop.
template <int D, bool kSums, ContactLaw Law, class Sink>
inline Sink pair_forces(const Law& law, const PairKernelInput& in, Sink sink, PairSums* sum = nullptr) {
#if defined(__AVX512F__) || defined(__AVX2__)
  constexpr int W = KernelLanes::kLanes;
  alignas(64) double xyz[4 * kStage];
  alignas(64) std::uint32_t first[kStage];
  SumLanes<KernelLanes> acc;
  for (std::int64_t s0 = in.begin; s0 < in.end; s0 += kStage) {
    const std::int64_t s1 = std::min(in.end, s0 + kStage);
    first_members(in, s0, s1, first);
    for (std::int64_t q = s0; q < s1; q += W)
      simd::pair_forces_block<D, kSums>(law, in, first + (q - s0), xyz + 4 * (q - s0), q,
                                        int(std::min<std::int64_t>(W, s1 - q)), acc);
    for (std::int64_t q = s0; q < s1; ++q) sink(q, first[q - s0], xyz + 4 * (q - s0));
  }
  if constexpr (kSums) *sum = simd::reduce_lanes(acc);
#else
  pair_forces_scalar<D, kSums>(law, in, sink, sum);
#endif
  return sink;
}

// The same forces written to out[4q .. 4q + 3] (fx fy fz 0) for each pair q
// of [in.begin, in.end), straight from the lanes: the per-pair buffer of
// forces.hpp's two-pass form. A short last chunk goes through the stack, so
// nothing past in.end is written (those slots may be another thread's).
template <int D, bool kSums, ContactLaw Law>
inline void pair_forces_to(const Law& law, const PairKernelInput& in, double* out, PairSums* sum = nullptr) {
#if defined(__AVX512F__) || defined(__AVX2__)
  constexpr int W = KernelLanes::kLanes;
  SumLanes<KernelLanes> acc;
  alignas(64) std::uint32_t first[kStage];
  for (std::int64_t s0 = in.begin; s0 < in.end; s0 += kStage) {  // stages a multiple of W: the same lanes
    const std::int64_t s1 = std::min(in.end, s0 + kStage);
    first_members(in, s0, s1, first);
    for (std::int64_t q = s0; q < s1; q += W) {
      const int lanes = int(std::min<std::int64_t>(W, s1 - q));
      alignas(64) double tail[4 * W];
      // One call site: the kernel is inlined once (two made GCC stop inlining the record transposes).
      simd::pair_forces_block<D, kSums>(law, in, first + (q - s0), lanes == W ? out + 4 * q : tail, q, lanes, acc);
      if (lanes < W) std::copy(tail, tail + 4 * lanes, out + 4 * q);
    }
  }
  if constexpr (kSums) *sum = simd::reduce_lanes(acc);
#else
  pair_forces_scalar<D, kSums>(
      law, in, [out](std::int64_t q, std::uint32_t, const double* fq) { std::copy(fq, fq + 4, out + 4 * q); }, sum);
#endif
}

}  // namespace granflow
