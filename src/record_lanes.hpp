// Packed particle records (64 bytes: x y z R vx vy vz unused; or 32 bytes:
// x y z R) into SIMD lanes: one aligned load per record, then a register
// transpose, instead of gathers. transpose_records(rec, col) puts field f of
// record k into lane k of col[f], f = 0..6 (0..3 for the 32-byte records).
#pragma once
#include "pair_kernel_types.hpp"
#include "simd.hpp"

namespace granflow::simd {

#if defined(__AVX512F__)
// GCC 12's unmasked unpack/shuffle intrinsics pass _mm512_undefined_pd(),
// a self-initialised variable, as the merge source, and -Wmaybe-uninitialized
// fires on it at every inlined use (GCC bug 105593, fixed in GCC 13). The
// zero-masking forms with all lanes selected compile to the same unmasked
// instructions and name no undefined value.
constexpr __mmask8 kAll8 = 0xFF;
inline __m512d unpacklo(__m512d a, __m512d b) { return _mm512_maskz_unpacklo_pd(kAll8, a, b); }
inline __m512d unpackhi(__m512d a, __m512d b) { return _mm512_maskz_unpackhi_pd(kAll8, a, b); }
template <int kImm>
inline __m512d shuffle_f64x2(__m512d a, __m512d b) {
  return _mm512_maskz_shuffle_f64x2(kAll8, a, b, kImm);
}

inline void transpose_records(const PackedParticle* const rec[8], V8 col[7]) {
  __m512d a[4], b[4];
  for (int k = 0; k < 4; ++k) {
    const __m512d r0 = _mm512_load_pd(rec[2 * k]), r1 = _mm512_load_pd(rec[2 * k + 1]);
    a[k] = unpacklo(r0, r1);
    b[k] = unpackhi(r0, r1);
  }
  constexpr int kEven = _MM_SHUFFLE(2, 0, 2, 0), kOdd = _MM_SHUFFLE(3, 1, 3, 1);
  const __m512d c0 = shuffle_f64x2<kEven>(a[0], a[1]), c1 = shuffle_f64x2<kOdd>(a[0], a[1]);
  const __m512d c2 = shuffle_f64x2<kEven>(a[2], a[3]), c3 = shuffle_f64x2<kOdd>(a[2], a[3]);
  const __m512d d0 = shuffle_f64x2<kEven>(b[0], b[1]), d1 = shuffle_f64x2<kOdd>(b[0], b[1]);
  const __m512d d2 = shuffle_f64x2<kEven>(b[2], b[3]), d3 = shuffle_f64x2<kOdd>(b[2], b[3]);
  col[0] = V8(shuffle_f64x2<kEven>(c0, c2));
  col[4] = V8(shuffle_f64x2<kOdd>(c0, c2));
  col[2] = V8(shuffle_f64x2<kEven>(c1, c3));
  col[6] = V8(shuffle_f64x2<kOdd>(c1, c3));
  col[1] = V8(shuffle_f64x2<kEven>(d0, d2));
  col[5] = V8(shuffle_f64x2<kOdd>(d0, d2));
  col[3] = V8(shuffle_f64x2<kEven>(d1, d3));
}

// Records 2k and 2k + 1 share a register; one unpack pairs the registers'
// fields, one two-source permute per field puts the lanes in record order.
inline void transpose_records(const PackedPosition* const rec[8], V8 col[4]) {
  __m512d two[4];
  for (int k = 0; k < 4; ++k)
    two[k] = _mm512_maskz_insertf64x4(kAll8, _mm512_castpd256_pd512(_mm256_load_pd(&rec[2 * k]->x)),
                                      _mm256_load_pd(&rec[2 * k + 1]->x), 1);
  // (x0 x2 z0 z2 x1 x3 z1 z3) of records 0-3, and of 4-7; then the y and R fields.
  const __m512d xz0 = unpacklo(two[0], two[1]), xz1 = unpacklo(two[2], two[3]);
  const __m512d yr0 = unpackhi(two[0], two[1]), yr1 = unpackhi(two[2], two[3]);
  const __m512i even = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13), odd = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  col[0] = V8(_mm512_permutex2var_pd(xz0, even, xz1));
  col[2] = V8(_mm512_permutex2var_pd(xz0, odd, xz1));
  col[1] = V8(_mm512_permutex2var_pd(yr0, even, yr1));
  col[3] = V8(_mm512_permutex2var_pd(yr0, odd, yr1));
}
#endif

#if defined(__AVX2__)
// Field f of the four 4-double rows p[k] into lane k of c[f], for the
// first `fields` fields.
inline void transpose4(const double* const p[4], V4* c, int fields) {
  const __m256d r0 = _mm256_load_pd(p[0]), r1 = _mm256_load_pd(p[1]);
  const __m256d r2 = _mm256_load_pd(p[2]), r3 = _mm256_load_pd(p[3]);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1),
                t1 = _mm256_unpackhi_pd(r0, r1);  // (0_0 1_0 0_2 1_2), (0_1 1_1 0_3 1_3)
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  c[0] = V4(_mm256_permute2f128_pd(t0, t2, 0x20));
  c[1] = V4(_mm256_permute2f128_pd(t1, t3, 0x20));
  c[2] = V4(_mm256_permute2f128_pd(t0, t2, 0x31));
  if (fields > 3) c[3] = V4(_mm256_permute2f128_pd(t1, t3, 0x31));
}

// Each record is two 4-double halves (x y z R | vx vy vz unused).
inline void transpose_records(const PackedParticle* const rec[4], V4 col[7]) {
  for (int half = 0; half < 2; ++half) {
    const double* p[4];
    for (int k = 0; k < 4; ++k) p[k] = reinterpret_cast<const double*>(rec[k]) + 4 * half;
    transpose4(p, col + 4 * half, half == 0 ? 4 : 3);  // field 7 is unused
  }
}

inline void transpose_records(const PackedPosition* const rec[4], V4 col[4]) {
  const double* p[4];
  for (int k = 0; k < 4; ++k) p[k] = &rec[k]->x;
  transpose4(p, col, 4);
}
#endif

}  // namespace granflow::simd
