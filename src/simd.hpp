// SIMD lane types with the operators the contact laws use, so the block
// pair kernel evaluates the very same law templates as the scalar loop:
// V8 (AVX-512, 8 doubles) and V4 (AVX2, 4 doubles), each defined when the
// target has it. Every operation is one IEEE-exact instruction (no fused
// multiply-add), so a lane gives the bits of the scalar expression.
//
// Besides the operators each type has the same small set of helpers the
// kernel is written against: load (aligned), first_lanes (blend by lane
// count), store_first (store the first n lanes), store_interleaved3,
// lane_sum (fixed order), two_bit_field (decode a field of packed words).
#pragma once
#include <algorithm>
#include <cstdint>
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
  return V8(_mm512_maskz_cvtepi32_pd(__mmask8(0xFF), _mm256_and_si256(_mm256_srli_epi32(w, kShift), _mm256_set1_epi32(3))));
}
// Lanes [0, n) of x, y, z stored interleaved: p[3k + 0..2] = x_k, y_k, z_k.
inline void store_interleaved3(double* p, int n, V8 x, V8 y, V8 z) {
  // Each output vector takes x and y lanes by one two-source permute, then
  // its z lanes by a second (indices 8..15 name the second source).
  const auto permute = [](__m512d a, __m512i idx, __m512d b) { return _mm512_permutex2var_pd(a, idx, b); };
  const __m512d xy0 = permute(x.v, _mm512_setr_epi64(0, 8, 0, 1, 9, 0, 2, 10), y.v);
  const __m512d xy1 = permute(x.v, _mm512_setr_epi64(0, 3, 11, 0, 4, 12, 0, 5), y.v);
  const __m512d xy2 = permute(x.v, _mm512_setr_epi64(13, 0, 6, 14, 0, 7, 15, 0), y.v);
  const __m512d out0 = permute(xy0, _mm512_setr_epi64(0, 1, 8, 3, 4, 9, 6, 7), z.v);
  const __m512d out1 = permute(xy1, _mm512_setr_epi64(10, 1, 2, 11, 4, 5, 12, 7), z.v);
  const __m512d out2 = permute(xy2, _mm512_setr_epi64(0, 13, 2, 3, 14, 5, 6, 15), z.v);
  const auto first = [x](int k) { return lane_mask(std::clamp(k, 0, 8), x); };
  _mm512_mask_storeu_pd(p, first(3 * n), out0);
  _mm512_mask_storeu_pd(p + 8, first(3 * n - 8), out1);
  _mm512_mask_storeu_pd(p + 16, first(3 * n - 16), out2);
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
inline void store_interleaved3(double* p, int n, V4 x, V4 y, V4 z) {
  alignas(32) double lane[3][4];
  _mm256_store_pd(lane[0], x.v);
  _mm256_store_pd(lane[1], y.v);
  _mm256_store_pd(lane[2], z.v);
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a) p[3 * k + a] = lane[a][k];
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
