// exp(x) of eight doubles for x in [-700, 0] (AVX-512), to about 1 ulp:
// x = k ln 2 + f with |f| <= ln 2 / 2 (Cody-Waite, two-part ln 2), e^f by
// its Taylor series to f^12 (remainder below 2e-16), times 2^k.
#pragma once
#ifdef __AVX512F__
#include <immintrin.h>

namespace granflow::analysis {

inline __m512d exp_pd(__m512d x) {
  const __m512d k = _mm512_roundscale_pd(_mm512_mul_pd(x, _mm512_set1_pd(1.4426950408889634)),
                                         _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512d f = _mm512_fnmadd_pd(k, _mm512_set1_pd(6.93147180369123816490e-01), x);
  f = _mm512_fnmadd_pd(k, _mm512_set1_pd(1.90821492927058770002e-10), f);
  // Horner from 1/12! down to 1.
  constexpr double kInvFactorial[13] = {
      1.0,        1.0,         1.0 / 2,      1.0 / 6,       1.0 / 24,       1.0 / 120,      1.0 / 720,
      1.0 / 5040, 1.0 / 40320, 1.0 / 362880, 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600};
  __m512d p = _mm512_set1_pd(kInvFactorial[12]);
  for (int n = 11; n >= 0; --n) p = _mm512_fmadd_pd(p, f, _mm512_set1_pd(kInvFactorial[n]));
  return _mm512_scalef_pd(p, k);
}

}  // namespace granflow::analysis
#endif
