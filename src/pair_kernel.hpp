// The innermost loop: the contact force of every stored pair, written to
// per-pair arrays (fx, fy, fz), and on request the pair sums of a sampled
// step (energy, spring and dashpot virials, contacts) in the same pass.
// Each particle's position, radius and velocity are packed into one 64-byte
// record, so an AVX-512 build loads one cache line per particle and
// transposes 8 of them into lanes instead of gathering. The scalar loop is
// the reference and the fallback; both evaluate the law of contact.hpp.
//
// Pair sums are made per block of kSumPairs consecutive stored pairs, and a
// thread always takes whole blocks: the block sums, and their total added in
// block order, do not depend on the thread count.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "contact.hpp"
#include "neighbours.hpp"
#include "pair_kernel_types.hpp"
#include "simd.hpp"

namespace granflow {

struct PairKernelInput {
  const PackedParticle* particles;
  const std::uint32_t* entry;  // packed partner + image code
  const std::uint32_t* first;  // first member of each pair
  std::int64_t begin, end;     // pair range
  double L, offset;            // lattice: shift = (n0 L + n1 offset, n1 L, n2 L)
  double gammadot;
};

struct PairForces {
  double* fx;
  double* fy;
  double* fz;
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

// Geometry of stored pair q from the packed records; a, b receive them.
template <int D>
[[gnu::always_inline]] inline PairGeometry<double> stored_pair(const PairKernelInput& in, std::int64_t q,
                                                               const PackedParticle*& a, const PackedParticle*& b) {
  const std::uint32_t e = in.entry[q];
  a = &in.particles[in.first[q]];
  b = &in.particles[PairEntry::index(e)];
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
    for (std::int64_t q = b0; q < b1; ++q) {
      const PackedParticle *a, *b;
      const PairGeometry<double> g = stored_pair<D>(in, q, a, b);
      const double vn = Law::uses_velocity ? normal_velocity(g, a->vx - b->vx, a->vy - b->vy, a->vz - b->vz, in.gammadot) : 0.0;
      const double fmag = where_touching(g.zeta, law.force_over_r(g, vn));
      out.fx[q] = g.dx * fmag;
      out.fy[q] = g.dy * fmag;
      out.fz[q] = g.dz * fmag;
      if constexpr (kSums) accumulate_contact(acc, law, g, vn);
    }
    if constexpr (kSums) sums[b0 / kSumPairs] = reduce_lanes(acc);
    b0 = b1;
  }
}

#if defined(__AVX512F__)
namespace simd {

// rows[k] = record of lane k; returns its columns 0..6 (x y z R vx vy vz).
inline void transpose8(const __m512d rows[8], __m512d col[7]) {
  __m512d a[4], b[4];
  for (int k = 0; k < 4; ++k) {
    a[k] = _mm512_unpacklo_pd(rows[2 * k], rows[2 * k + 1]);
    b[k] = _mm512_unpackhi_pd(rows[2 * k], rows[2 * k + 1]);
  }
  constexpr int kEven = _MM_SHUFFLE(2, 0, 2, 0), kOdd = _MM_SHUFFLE(3, 1, 3, 1);
  const __m512d c0 = _mm512_shuffle_f64x2(a[0], a[1], kEven), c1 = _mm512_shuffle_f64x2(a[0], a[1], kOdd);
  const __m512d c2 = _mm512_shuffle_f64x2(a[2], a[3], kEven), c3 = _mm512_shuffle_f64x2(a[2], a[3], kOdd);
  const __m512d d0 = _mm512_shuffle_f64x2(b[0], b[1], kEven), d1 = _mm512_shuffle_f64x2(b[0], b[1], kOdd);
  const __m512d d2 = _mm512_shuffle_f64x2(b[2], b[3], kEven), d3 = _mm512_shuffle_f64x2(b[2], b[3], kOdd);
  col[0] = _mm512_shuffle_f64x2(c0, c2, kEven);
  col[4] = _mm512_shuffle_f64x2(c0, c2, kOdd);
  col[2] = _mm512_shuffle_f64x2(c1, c3, kEven);
  col[6] = _mm512_shuffle_f64x2(c1, c3, kOdd);
  col[1] = _mm512_shuffle_f64x2(d0, d2, kEven);
  col[5] = _mm512_shuffle_f64x2(d0, d2, kOdd);
  col[3] = _mm512_shuffle_f64x2(d1, d3, kEven);
}

inline PairSums reduce_lanes(const SumLanes<V8>& s) {
  alignas(64) double lane[8];
  const auto sum = [&](V8 x) {
    _mm512_store_pd(lane, x.v);
    double t = 0;
    for (double v : lane) t += v;  // fixed lane order
    return t;
  };
  PairSums out;
  out.energy = sum(s.energy);
  out.elastic_force = sum(s.elastic_force);
  out.contacts = std::int64_t(sum(s.contacts));
  for (int k = 0; k < kSymmetric; ++k) {
    out.virial_elastic[k] = sum(s.elastic[k]);
    out.virial_damping[k] = sum(s.damping[k]);
  }
  return out;
}

// Pairs q0 .. q0 + lanes - 1.
template <int D, bool kSums, class Law>
[[gnu::always_inline]] inline void pair_forces_block(const Law& law, const PairKernelInput& in, const PairForces& out,
                                                     std::int64_t q0, int lanes, SumLanes<V8>& acc) {
  __m512d ri[8], rj[8], ci[7], cj[7];
  alignas(64) double n0[8], n1[8], n2[8];
  for (int k = 0; k < 8; ++k) {
    const std::int64_t q = q0 + (k < lanes ? k : 0);  // idle lanes repeat a valid pair
    const std::uint32_t e = in.entry[q];
    const int code = PairEntry::code(e);
    ri[k] = _mm512_load_pd(&in.particles[in.first[q]]);
    rj[k] = _mm512_load_pd(&in.particles[PairEntry::index(e)]);
    n0[k] = PairEntry::image(code, 0);
    n1[k] = PairEntry::image(code, 1);
    n2[k] = PairEntry::image(code, 2);
  }
  transpose8(ri, ci);
  transpose8(rj, cj);
  const V8 L(in.L), off(in.offset);
  const V8 dx = (V8(ci[0]) - V8(cj[0])) - (V8(_mm512_load_pd(n0)) * L + V8(_mm512_load_pd(n1)) * off);
  const V8 dy = (V8(ci[1]) - V8(cj[1])) - V8(_mm512_load_pd(n1)) * L;
  const V8 dz = D == 3 ? (V8(ci[2]) - V8(cj[2])) - V8(_mm512_load_pd(n2)) * L : V8(0.0);
  const __mmask8 valid = __mmask8((1u << lanes) - 1u);
  // Idle lanes get no overlap, so they add nothing to the sums.
  const V8 contact_distance(_mm512_mask_mov_pd(_mm512_set1_pd(-1.0), valid, _mm512_add_pd(ci[3], cj[3])));
  const PairGeometry<V8> g = pair_geometry(dx, dy, dz, contact_distance);
  V8 vn(0.0);
  if constexpr (Law::uses_velocity)
    vn = normal_velocity(g, V8(ci[4]) - V8(cj[4]), V8(ci[5]) - V8(cj[5]), V8(ci[6]) - V8(cj[6]), V8(in.gammadot));
  const V8 fmag = where_touching(g.zeta, law.force_over_r(g, vn));
  _mm512_mask_storeu_pd(out.fx + q0, valid, (dx * fmag).v);
  _mm512_mask_storeu_pd(out.fy + q0, valid, (dy * fmag).v);
  _mm512_mask_storeu_pd(out.fz + q0, valid, (dz * fmag).v);
  if constexpr (kSums) accumulate_contact(acc, law, g, vn);
}

}  // namespace simd
#endif

// Forces (and with kSums the block sums) of the pairs [in.begin, in.end).
template <int D, bool kSums, class Law>
inline void pair_forces(const Law& law, const PairKernelInput& in, const PairForces& out, PairSums* sums = nullptr) {
#if defined(__AVX512F__)
  for (std::int64_t b0 = in.begin; b0 < in.end;) {
    const std::int64_t b1 = std::min(in.end, (b0 / kSumPairs + 1) * kSumPairs);
    SumLanes<simd::V8> acc;
    for (std::int64_t q = b0; q < b1; q += 8)
      simd::pair_forces_block<D, kSums>(law, in, out, q, int(std::min<std::int64_t>(8, b1 - q)), acc);
    if constexpr (kSums) sums[b0 / kSumPairs] = simd::reduce_lanes(acc);
    b0 = b1;
  }
#else
  pair_forces_scalar<D, kSums>(law, in, out, in.begin, in.end, sums);
#endif
}

}  // namespace granflow
