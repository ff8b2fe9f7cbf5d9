// SIMD lane types with the operators the contact laws use, so the block
// pair kernel evaluates the very same law templates as the scalar loop:
// V8 (AVX-512, 8 doubles) and V4 (AVX2, 4 doubles), each defined when the
// target has it. Every operation is one IEEE-exact instruction (no fused
// multiply-add), so a lane gives the bits of the scalar expression.
//
// Besides the operators each type has the same small set of helpers the
// kernel is written against: load (aligned), first_lanes (blend by lane
// count), store_first (store the first n lanes), lane_sum (fixed order),
// two_bit_field (decode a field of packed words), interleave4 (lanes as
// x y z 0 quadruples).
#pragma once
#include <cstdint>
#include <type_traits>
#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

namespace granflow::simd {

#if defined(__AVX512F__)
struct V8 {
  static constexpr int kLanes = 8;
  __m512d v;
  // Zero, not indeterminate: GCC 12 cannot follow arrays of registers
  // through the inlined intrinsics and warns -Wmaybe-uninitialized otherwise.
  V8() : v(_mm512_setzero_pd()) {}
  explicit V8(__m512d x) : v(x) {}
  explicit V8(double x) : v(_mm512_set1_pd(x)) {}
};

inline V8 operator+(V8 a, V8 b) { return V8(_mm512_add_pd(a.v, b.v)); }
inline V8 operator-(V8 a, V8 b) { return V8(_mm512_sub_pd(a.v, b.v)); }
inline V8 operator*(V8 a, V8 b) { return V8(_mm512_mul_pd(a.v, b.v)); }
inline V8 operator/(V8 a, V8 b) { return V8(_mm512_div_pd(a.v, b.v)); }
inline V8& operator+=(V8& a, V8 b) { return a = a + b; }
// Zero-masked with all lanes: the unmasked form trips GCC bug 105593 (see
// record_lanes.hpp); same instruction.
inline V8 sqrt(V8 a) { return V8(_mm512_maskz_sqrt_pd(__mmask8(0xFF), a.v)); }

inline V8 load(const double* p, V8) { return V8(_mm512_load_pd(p)); }
inline __mmask8 lane_mask(int n, V8) { return __mmask8((1u << n) - 1u); }
// Lanes [0, n) of a, the others of b.
inline V8 first_lanes(int n, V8 a, V8 b) { return V8(_mm512_mask_mov_pd(b.v, lane_mask(n, b), a.v)); }
inline void store_first(double* p, int n, V8 x) { _mm512_mask_storeu_pd(p, lane_mask(n, x), x.v); }
inline double lane_sum(V8 x) {
  alignas(64) double lane[8];
  _mm512_store_pd(lane, x.v);
  double t = 0;
  for (double v : lane) t += v;  // fixed lane order
  return t;
}
// Lane k: the 2-bit field at bit kShift of p[k], as a double (one vector
// decode of 8 packed words instead of 8 scalar ones).
template <int kShift>
inline V8 two_bit_field(const std::uint32_t* p, V8) {
  const __m256i w = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  // Zero-masked with all lanes, as sqrt (GCC bug 105593).
  return V8(
      _mm512_maskz_cvtepi32_pd(__mmask8(0xFF), _mm256_and_si256(_mm256_srli_epi32(w, kShift), _mm256_set1_epi32(3))));
}
// Lane k of x, y, z at out[4k .. 4k + 2], out[4k + 3] = 0 (out: 32
// doubles): each pair's force as one 4-double load for its reader.
inline void interleave4(double* out, V8 x, V8 y, V8 z) {
  // Zero-masked with all lanes, as sqrt (GCC bug 105593).
  const __mmask8 all(0xFF);
  const __m512d zero = _mm512_setzero_pd();
  const __m512d xy_even = _mm512_maskz_unpacklo_pd(all, x.v, y.v), xy_odd = _mm512_maskz_unpackhi_pd(all, x.v, y.v);
  const __m512d z_even = _mm512_maskz_unpacklo_pd(all, z.v, zero), z_odd = _mm512_maskz_unpackhi_pd(all, z.v, zero);
  // 128-bit lanes: [xy0 xy2 z0 z2] and [xy1 xy3 z1 z3], then pairs 4..7.
  const auto shuffle = [all](__m512d a, __m512d b, auto imm) {
    return _mm512_maskz_shuffle_f64x2(all, a, b, decltype(imm)::value);
  };
  using lo_lo = std::integral_constant<int, 0x44>;
  using hi_hi = std::integral_constant<int, 0xEE>;
  using even = std::integral_constant<int, 0x88>;
  using odd = std::integral_constant<int, 0xDD>;
  const __m512d p0 = shuffle(xy_even, z_even, lo_lo{}), q0 = shuffle(xy_odd, z_odd, lo_lo{});
  const __m512d p1 = shuffle(xy_even, z_even, hi_hi{}), q1 = shuffle(xy_odd, z_odd, hi_hi{});
  _mm512_storeu_pd(out, shuffle(p0, q0, even{}));
  _mm512_storeu_pd(out + 8, shuffle(p0, q0, odd{}));
  _mm512_storeu_pd(out + 16, shuffle(p1, q1, even{}));
  _mm512_storeu_pd(out + 24, shuffle(p1, q1, odd{}));
}
// x where zeta > 0, else 0: the lane form of contact.hpp's where_touching.
inline V8 where_positive(V8 zeta, V8 x) {
  return V8(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(zeta.v, _mm512_setzero_pd(), _CMP_GT_OQ), x.v));
}
#endif

#if defined(__AVX2__)
struct V4 {
  static constexpr int kLanes = 4;
  __m256d v;
  V4() : v(_mm256_setzero_pd()) {}  // zero for the same reason as V8
  explicit V4(__m256d x) : v(x) {}
  explicit V4(double x) : v(_mm256_set1_pd(x)) {}
};

inline V4 operator+(V4 a, V4 b) { return V4(_mm256_add_pd(a.v, b.v)); }
inline V4 operator-(V4 a, V4 b) { return V4(_mm256_sub_pd(a.v, b.v)); }
inline V4 operator*(V4 a, V4 b) { return V4(_mm256_mul_pd(a.v, b.v)); }
inline V4 operator/(V4 a, V4 b) { return V4(_mm256_div_pd(a.v, b.v)); }
inline V4& operator+=(V4& a, V4 b) { return a = a + b; }
inline V4 sqrt(V4 a) { return V4(_mm256_sqrt_pd(a.v)); }

inline V4 load(const double* p, V4) { return V4(_mm256_load_pd(p)); }
// All bits set in lanes [0, n), as AVX2's maskstore and blendv want it.
inline __m256i lane_mask(int n, V4) {
  return _mm256_cmpgt_epi64(_mm256_set1_epi64x(n), _mm256_setr_epi64x(0, 1, 2, 3));
}
inline V4 first_lanes(int n, V4 a, V4 b) {
  return V4(_mm256_blendv_pd(b.v, a.v, _mm256_castsi256_pd(lane_mask(n, a))));
}
inline void store_first(double* p, int n, V4 x) { _mm256_maskstore_pd(p, lane_mask(n, x), x.v); }
inline double lane_sum(V4 x) {
  alignas(32) double lane[4];
  _mm256_store_pd(lane, x.v);
  double t = 0;
  for (double v : lane) t += v;  // fixed lane order
  return t;
}
template <int kShift>
inline V4 two_bit_field(const std::uint32_t* p, V4) {
  const __m128i w = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  return V4(_mm256_cvtepi32_pd(_mm_and_si128(_mm_srli_epi32(w, kShift), _mm_set1_epi32(3))));
}
inline void interleave4(double* out, V4 x, V4 y, V4 z) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d xy_even = _mm256_unpacklo_pd(x.v, y.v), xy_odd = _mm256_unpackhi_pd(x.v, y.v);
  const __m256d z_even = _mm256_unpacklo_pd(z.v, zero), z_odd = _mm256_unpackhi_pd(z.v, zero);
  _mm256_storeu_pd(out, _mm256_permute2f128_pd(xy_even, z_even, 0x20));
  _mm256_storeu_pd(out + 4, _mm256_permute2f128_pd(xy_odd, z_odd, 0x20));
  _mm256_storeu_pd(out + 8, _mm256_permute2f128_pd(xy_even, z_even, 0x31));
  _mm256_storeu_pd(out + 12, _mm256_permute2f128_pd(xy_odd, z_odd, 0x31));
}
inline V4 where_positive(V4 zeta, V4 x) {
  return V4(_mm256_and_pd(_mm256_cmp_pd(zeta.v, _mm256_setzero_pd(), _CMP_GT_OQ), x.v));
}
#endif

}  // namespace granflow::simd

namespace granflow {
// The laws call where_touching unqualified; these overloads are its lane forms.
#if defined(__AVX512F__)
inline simd::V8 where_touching(simd::V8 zeta, simd::V8 x) { return simd::where_positive(zeta, x); }
#endif
#if defined(__AVX2__)
inline simd::V4 where_touching(simd::V4 zeta, simd::V4 x) { return simd::where_positive(zeta, x); }
#endif
}  // namespace granflow
