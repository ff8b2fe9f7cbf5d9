// The pair-list build's inner loop: which of a run of candidates, the
// particles q0 .. q1 - 1 (sorted by cell: a stencil row's cells are one
// run), are partners j > i of particle i within the list cutoff, seen
// through one lattice image. The AVX-512 path tests 8 candidates at a time
// and appends the kept ones in order with a compress store; the scalar
// loop is the reference. Both make the same comparisons of the same numbers, so they
// keep the same pairs in the same order.
#pragma once
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#endif

#include "vec.hpp"

namespace granflow {

struct CandidateRun {
  std::uint32_t begin, end;  // particle indices
  int code;                  // image code of the run's cells
};

// Pair (i, j) is kept when |r_i - r_j - shift|^2 < (reach_i + R_j)^2, with
// reach_i = R_i + skin; `code` is the image code already shifted into
// place (PairEntry). The candidates are j = q0 .. q1 - 1, or with
// `members` (particles not sorted by cell) j = members[q] for those q.
template <int D>
inline std::size_t append_candidates_scalar(const Vec<D>* position, const double* radius, std::uint32_t i,
                                            const Vec<D>& ri, double reach_i, const Vec<D>& shift, std::uint32_t code,
                                            std::uint32_t q0, std::uint32_t q1, std::uint32_t* out, std::size_t len,
                                            const std::uint32_t* members = nullptr) {
  for (std::uint32_t q = q0; q < q1; ++q) {
    const std::uint32_t j = members ? members[q] : q;
    const Vec<D> dr = ri - position[j] - shift;
    const double reach = reach_i + radius[j];
    out[len] = j | code;  // branch-free append: always write, keep it when it is a pair
    len += (j > i) & (norm2(dr) < reach * reach);
  }
  return len;
}

#if defined(__AVX512F__) && defined(__AVX512VL__)
// The coordinates of m <= 8 consecutive particles (D packed doubles each,
// from p) as lanes: D contiguous masked loads (nothing read past the m-th)
// and two-source permutes, which cost less here than three gathers.
template <int D>
[[gnu::always_inline]] inline void load_coordinates(const double* p, unsigned m, __m512d& x, __m512d& y, __m512d& z) {
  const auto first = [](unsigned k) { return __mmask8(k >= 8 ? 0xff : (1u << k) - 1); };
  const unsigned doubles = D * m;
  const __m512d a = _mm512_maskz_loadu_pd(first(doubles), p);
  const __m512d b = _mm512_maskz_loadu_pd(first(doubles > 8 ? doubles - 8 : 0), p + 8);
  if constexpr (D == 2) {
    x = _mm512_permutex2var_pd(a, _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), b);
    y = _mm512_permutex2var_pd(a, _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15), b);
  } else {
    const __m512d c = _mm512_maskz_loadu_pd(first(doubles > 16 ? doubles - 16 : 0), p + 16);
    // Index k of the 24 doubles: a holds 0-7, b 8-15, c 16-23.
    x = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), b),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13), c);
    y = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), b),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14), c);
    z = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), b),
                               _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15), c);
  }
}
#endif

// The same pairs, by the widest path this build has. out must have room for
// q1 - q0 more entries.
template <int D>
inline std::size_t append_candidates(const Vec<D>* position, const double* radius, std::uint32_t i, const Vec<D>& ri,
                                     double reach_i, const Vec<D>& shift, std::uint32_t code, std::uint32_t q0,
                                     std::uint32_t q1, std::uint32_t* out, std::size_t len) {
#if defined(__AVX512F__) && defined(__AVX512VL__)
  static_assert(sizeof(Vec<D>) == D * sizeof(double), "positions are D packed doubles");
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m512d xi = _mm512_set1_pd(ri[0]), yi = _mm512_set1_pd(ri[1]), zi = _mm512_set1_pd(ri[D - 1]);
  const __m512d sx = _mm512_set1_pd(shift[0]), sy = _mm512_set1_pd(shift[1]), sz = _mm512_set1_pd(shift[D - 1]);
  const __m512d reach_iv = _mm512_set1_pd(reach_i);
  const __m256i iv = _mm256_set1_epi32(int(i)), codev = _mm256_set1_epi32(int(code));
  for (std::uint32_t q = q0; q < q1; q += 8) {
    const unsigned m = q1 - q < 8 ? q1 - q : 8;
    const __mmask8 live = __mmask8((1u << m) - 1);
    __m512d x, y, z = _mm512_setzero_pd();
    load_coordinates<D>(reinterpret_cast<const double*>(position + q), m, x, y, z);
    const __m512d dx = _mm512_sub_pd(_mm512_sub_pd(xi, x), sx);
    const __m512d dy = _mm512_sub_pd(_mm512_sub_pd(yi, y), sy);
    __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    if constexpr (D == 3) {
      const __m512d dz = _mm512_sub_pd(_mm512_sub_pd(zi, z), sz);
      d2 = _mm512_add_pd(d2, _mm512_mul_pd(dz, dz));
    }
    const __m512d reach = _mm512_add_pd(reach_iv, _mm512_maskz_loadu_pd(live, radius + q));
    const __m256i j = _mm256_add_epi32(_mm256_set1_epi32(int(q)), lane);
    const __mmask8 keep =
        _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ) & _mm256_cmpgt_epu32_mask(j, iv);
    _mm256_mask_compressstoreu_epi32(out + len, keep, _mm256_or_si256(j, codev));
    len += std::size_t(__builtin_popcount(keep));
  }
  return len;
#else
  return append_candidates_scalar<D>(position, radius, i, ri, reach_i, shift, code, q0, q1, out, len);
#endif
}

}  // namespace granflow
