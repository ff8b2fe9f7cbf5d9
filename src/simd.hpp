// Eight double lanes (AVX-512) with the operators the contact laws use, so
// the SIMD pair kernel evaluates the very same law templates as the scalar one.
#pragma once
#if defined(__AVX512F__)
#include <immintrin.h>

namespace granflow::simd {

struct V8 {
  __m512d v;
  V8() = default;
  explicit V8(__m512d x) : v(x) {}
  explicit V8(double x) : v(_mm512_set1_pd(x)) {}
};

inline V8 operator+(V8 a, V8 b) { return V8(_mm512_add_pd(a.v, b.v)); }
inline V8 operator-(V8 a, V8 b) { return V8(_mm512_sub_pd(a.v, b.v)); }
inline V8 operator*(V8 a, V8 b) { return V8(_mm512_mul_pd(a.v, b.v)); }
inline V8 operator/(V8 a, V8 b) { return V8(_mm512_div_pd(a.v, b.v)); }
inline V8& operator+=(V8& a, V8 b) { return a = a + b; }
inline V8 sqrt(V8 a) { return V8(_mm512_sqrt_pd(a.v)); }

inline __mmask8 touching(V8 zeta) { return _mm512_cmp_pd_mask(zeta.v, _mm512_setzero_pd(), _CMP_GT_OQ); }

}  // namespace granflow::simd

namespace granflow {
// x where the pair touches (zeta > 0), else 0: the SIMD form of contact.hpp's.
inline simd::V8 where_touching(simd::V8 zeta, simd::V8 x) { return simd::V8(_mm512_maskz_mov_pd(simd::touching(zeta), x.v)); }
}  // namespace granflow
#endif
