// The inner loop of C_pair: one particle i against a block of particles
// (SoA, padded to whole lanes), binned in r without branches.
//
// Each lane's r^2 and du_i . du_j are computed exactly as a scalar loop
// would (same operations, same order, no contraction), so the bins and sums
// do not depend on the vector width. Pairs out of reach (or masked) go to
// one of kLanes spill bins past the end, which keeps the loop branch-free
// and the spill updates off a single dependency chain.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#ifdef __AVX512F__
#include <immintrin.h>
#endif

namespace granflow::analysis {

inline constexpr int kLanes = 8;  // block width: one AVX-512 register of doubles

struct alignas(32) PairBin {
  double dot = 0, dot2 = 0, count = 0, unused = 0;  // count as double: exact below 2^53
};

template <int D>
class PairHistogram {
 public:
  PairHistogram(int bins, double r_max, double dr) : bins_(bins), r2max_(r_max * r_max), inv_dr_(1 / dr) {}

  void clear() { h_.assign(bins_ + kLanes, PairBin{}); }
  const PairBin& operator[](int b) const { return h_[b]; }

  // Pairs of i (position ri, already minus the image shift; field ui)
  // with block entries t in [t_begin, t_end) (a multiple of kLanes long)
  // that have t > t_min. x[a], u[a]: component a of the block's arrays.
  void add(const double* ri, const double* ui, const double* const* x, const double* const* u, std::uint32_t t_begin,
           std::uint32_t t_end, std::int64_t t_min) {
    for (std::uint32_t t0 = t_begin; t0 < t_end; t0 += kLanes) {
      alignas(64) int bin[kLanes];
      alignas(64) double dots[kLanes];
      if (!lanes(ri, ui, x, u, t0, t_min, bin, dots)) continue;  // the whole block out of reach
      for (int l = 0; l < kLanes; ++l) {
#ifdef __AVX512F__
        double* h = &h_[bin[l]].dot;  // one 32-byte load and store per pair
        _mm256_store_pd(h, _mm256_add_pd(_mm256_load_pd(h), _mm256_setr_pd(dots[l], dots[l] * dots[l], 1, 0)));
#else
        PairBin& h = h_[bin[l]];
        h.dot += dots[l];
        h.dot2 += dots[l] * dots[l];
        h.count += 1;
#endif
      }
    }
  }

 private:
  // bin[l] and dots[l] of block entry t0 + l; false if no lane is in reach.
  bool lanes(const double* ri, const double* ui, const double* const* x, const double* const* u, std::uint32_t t0,
             std::int64_t t_min, int* bin, double* dots) const {
#ifdef __AVX512F__
    __m512d r2 = _mm512_setzero_pd(), dot = _mm512_setzero_pd();
    for (int a = 0; a < D; ++a) {
      const __m512d d = _mm512_sub_pd(_mm512_set1_pd(ri[a]), _mm512_load_pd(x[a] + t0));
      r2 = _mm512_add_pd(r2, _mm512_mul_pd(d, d));
      dot = _mm512_add_pd(dot, _mm512_mul_pd(_mm512_set1_pd(ui[a]), _mm512_load_pd(u[a] + t0)));
    }
    // t > t_min: all lanes, none, or the lanes above t_min - t0.
    const std::int64_t skip = std::clamp<std::int64_t>(t_min - std::int64_t(t0) + 1, 0, kLanes);
    const __mmask8 in = _mm512_cmp_pd_mask(r2, _mm512_set1_pd(r2max_), _CMP_LT_OQ) & __mmask8(0xFFu << skip);
    const __m512d r = _mm512_min_pd(_mm512_set1_pd(bins_ - 1), _mm512_mul_pd(_mm512_sqrt_pd(r2), _mm512_set1_pd(inv_dr_)));
    const __m256i spill = _mm256_add_epi32(_mm256_set1_epi32(bins_), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    _mm256_store_si256(reinterpret_cast<__m256i*>(bin), _mm256_mask_blend_epi32(in, spill, _mm512_cvttpd_epi32(r)));
    _mm512_store_pd(dots, dot);
    return in != 0;
#else
    bool any = false;
    for (int l = 0; l < kLanes; ++l) {
      const std::uint32_t t = t0 + l;
      double r2 = 0, dot = 0;
      for (int a = 0; a < D; ++a) {
        const double d = ri[a] - x[a][t];
        r2 += d * d;
        dot += ui[a] * u[a][t];
      }
      const bool in = r2 < r2max_ && std::int64_t(t) > t_min;
      bin[l] = in ? int(std::min(double(bins_ - 1), std::sqrt(r2) * inv_dr_)) : bins_ + l;
      dots[l] = dot;
      any = any || in;
    }
    return any;
#endif
  }

  int bins_;
  double r2max_, inv_dr_;
  std::vector<PairBin> h_;
};

}  // namespace granflow::analysis
