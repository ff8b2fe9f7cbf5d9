// The innermost loop: the spring-dashpot force of every stored pair,
// written to per-pair arrays (fx, fy, fz). Each particle's position, radius
// and velocity are packed into one 64-byte record, so an AVX-512 build loads
// one cache line per particle and transposes 8 of them into lanes, instead
// of gathering component by component. The scalar loop is the reference and
// the fallback; both evaluate the same expression for each pair.
#pragma once
#include <cmath>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "neighbours.hpp"
#include "pair_kernel_types.hpp"

namespace granflow {

struct PairKernelInput {
  const PackedParticle* particles;
  const std::uint32_t* entry;  // packed partner + image code
  const std::uint32_t* first;  // first member of each pair
  std::int64_t begin, end;     // pair range
  double L, offset;            // lattice: shift = (n0 L + n1 offset, n1 L, n2 L)
  double stiffness, damping, gammadot;
};

struct PairForces {
  double* fx;
  double* fy;
  double* fz;
};

template <int D>
inline void pair_forces_scalar(const PairKernelInput& in, const PairForces& out, std::int64_t begin,
                               std::int64_t end) {
  for (std::int64_t q = begin; q < end; ++q) {
    const std::uint32_t e = in.entry[q];
    const PackedParticle& a = in.particles[in.first[q]];
    const PackedParticle& b = in.particles[PairEntry::index(e)];
    const int code = PairEntry::code(e);
    const double n0 = PairEntry::image(code, 0), n1 = PairEntry::image(code, 1);
    const double dx = a.x - b.x - (n0 * in.L + n1 * in.offset);
    const double dy = a.y - b.y - n1 * in.L;
    const double dz = D == 3 ? a.z - b.z - PairEntry::image(code, 2) * in.L : 0.0;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double vdr = (a.vx - b.vx) * dx + (a.vy - b.vy) * dy + (a.vz - b.vz) * dz;
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double zeta = a.radius + b.radius - r;
    // True relative velocity: peculiar part plus the shear flow across dr.
    const double vn = (vdr + in.gammadot * dy * dx) * inv_r;
    const double fmag = zeta > 0 ? (in.stiffness * zeta - in.damping * vn) * inv_r : 0.0;
    out.fx[q] = dx * fmag;
    out.fy[q] = dy * fmag;
    out.fz[q] = dz * fmag;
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

template <int D>
[[gnu::always_inline]] inline void pair_forces_block(const PairKernelInput& in, const PairForces& out, std::int64_t q0, int lanes) {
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
  const __m512d L = _mm512_set1_pd(in.L), off = _mm512_set1_pd(in.offset);
  const __m512d m0 = _mm512_load_pd(n0), m1 = _mm512_load_pd(n1);
  const __m512d dx = _mm512_sub_pd(_mm512_sub_pd(ci[0], cj[0]),
                                   _mm512_add_pd(_mm512_mul_pd(m0, L), _mm512_mul_pd(m1, off)));
  const __m512d dy = _mm512_sub_pd(_mm512_sub_pd(ci[1], cj[1]), _mm512_mul_pd(m1, L));
  const __m512d dz = D == 3 ? _mm512_sub_pd(_mm512_sub_pd(ci[2], cj[2]), _mm512_mul_pd(_mm512_load_pd(n2), L))
                            : _mm512_setzero_pd();
  const __m512d r2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
  const __m512d vdr = _mm512_add_pd(
      _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(ci[4], cj[4]), dx), _mm512_mul_pd(_mm512_sub_pd(ci[5], cj[5]), dy)),
      _mm512_mul_pd(_mm512_sub_pd(ci[6], cj[6]), dz));
  const __m512d r = _mm512_sqrt_pd(r2);
  const __m512d inv_r = _mm512_div_pd(_mm512_set1_pd(1.0), r);
  const __m512d zeta = _mm512_sub_pd(_mm512_add_pd(ci[3], cj[3]), r);
  const __m512d vn = _mm512_mul_pd(_mm512_add_pd(vdr, _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(in.gammadot), dy), dx)), inv_r);
  const __m512d f = _mm512_mul_pd(_mm512_sub_pd(_mm512_mul_pd(_mm512_set1_pd(in.stiffness), zeta),
                                                _mm512_mul_pd(_mm512_set1_pd(in.damping), vn)),
                                  inv_r);
  const __mmask8 touching = _mm512_cmp_pd_mask(zeta, _mm512_setzero_pd(), _CMP_GT_OQ);
  const __m512d fmag = _mm512_maskz_mov_pd(touching, f);
  const __mmask8 valid = __mmask8((1u << lanes) - 1u);
  _mm512_mask_storeu_pd(out.fx + q0, valid, _mm512_mul_pd(dx, fmag));
  _mm512_mask_storeu_pd(out.fy + q0, valid, _mm512_mul_pd(dy, fmag));
  _mm512_mask_storeu_pd(out.fz + q0, valid, _mm512_mul_pd(dz, fmag));
}

}  // namespace simd
#endif

// Forces of the pairs [in.begin, in.end).
template <int D>
inline void pair_forces(const PairKernelInput& in, const PairForces& out) {
#if defined(__AVX512F__)
  for (std::int64_t q = in.begin; q < in.end; q += 8)
    simd::pair_forces_block<D>(in, out, q, int(std::min<std::int64_t>(8, in.end - q)));
#else
  pair_forces_scalar<D>(in, out, in.begin, in.end);
#endif
}

}  // namespace granflow
