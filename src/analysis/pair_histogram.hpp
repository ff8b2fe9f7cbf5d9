// The inner loop of C_pair: one particle i against a block of particles
// (SoA, padded to whole lanes), binned in r without branches.
//
// Each lane's r^2 and du_i . du_j are computed exactly as a scalar loop
// would (same operations, same order, no contraction), so the bins do not
// depend on the vector width. Lanes update separate copies of the
// histogram (summed in copy order when read): neighbouring pairs of a block
// often fall in the same bin, and one shared copy would chain their updates
// through memory. Pairs out of reach (or masked) go to their copy's spill bin
// past the end, which keeps the loop branch-free.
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
// Lane l updates copy l % kCopies: 4 copies measured faster than 1, 2 or 8
// (8 copies outgrow L1).
inline constexpr int kCopyShift = 2, kCopies = 1 << kCopyShift;

struct alignas(32) PairBin {
  double dot = 0, dot2 = 0, count = 0, unused = 0;  // count as double: exact below 2^53
};

template <int D>
class PairHistogram {
 public:
  PairHistogram(int bins, double r_max, double dr) : bins_(bins), r2max_(r_max * r_max), inv_dr_(1 / dr) {}

  void clear() { h_.assign(std::size_t(bins_ + 1) * kCopies, PairBin{}); }
  // Bin b: the copies summed in copy order.
  PairBin operator[](int b) const {
    PairBin sum;
    for (int l = 0; l < kCopies; ++l) {
      const PairBin& h = h_[std::size_t(b) * kCopies + l];
      sum.dot += h.dot;
      sum.dot2 += h.dot2;
      sum.count += h.count;
    }
    return sum;
  }

  // Pairs of i (position ri, already minus the image shift; field ui)
  // with block entries t in [t_begin, t_end) (a multiple of kLanes long)
  // that have t > t_min. x[a], u[a]: component a of the block's arrays.
  void add(const double* ri, const double* ui, const double* const* x, const double* const* u, std::uint32_t t_begin,
           std::uint32_t t_end, std::int64_t t_min) {
#ifdef __AVX512F__
    // Everything in locals: the histogram stores cannot alias them, so
    // nothing is reloaded inside the loop.
    PairBin* const hist = h_.data();
    const double* xa[D];
    const double* ua[D];
    __m512d rv[D], uv[D];
    for (int a = 0; a < D; ++a) {
      xa[a] = x[a];
      ua[a] = u[a];
      rv[a] = _mm512_set1_pd(ri[a]);
      uv[a] = _mm512_set1_pd(ui[a]);
    }
    const __m512d r2max = _mm512_set1_pd(r2max_), inv_dr = _mm512_set1_pd(inv_dr_), last = _mm512_set1_pd(bins_ - 1);
    const __m256i spill = _mm256_set1_epi32(bins_ * kCopies);
    const __m128d one_zero = _mm_setr_pd(1, 0);
    for (std::uint32_t t0 = t_begin; t0 < t_end; t0 += kLanes) {
      __m512d r2 = _mm512_setzero_pd(), dot = _mm512_setzero_pd();
      for (int a = 0; a < D; ++a) {
        const __m512d d = _mm512_sub_pd(rv[a], _mm512_loadu_pd(xa[a] + t0));
        r2 = _mm512_add_pd(r2, _mm512_mul_pd(d, d));
        dot = _mm512_add_pd(dot, _mm512_mul_pd(uv[a], _mm512_loadu_pd(ua[a] + t0)));
      }
      // t > t_min: all lanes, none, or the lanes above t_min - t0.
      const std::int64_t skip = std::clamp<std::int64_t>(t_min - std::int64_t(t0) + 1, 0, kLanes);
      const __mmask8 in = _mm512_cmp_pd_mask(r2, r2max, _CMP_LT_OQ) & __mmask8(0xFFu << skip);
      if (in == 0) continue;  // the whole block out of reach
      const __m512d r = _mm512_min_pd(last, _mm512_mul_pd(_mm512_sqrt_pd(r2), inv_dr));
      alignas(32) int bin[kLanes];
      _mm256_store_si256(reinterpret_cast<__m256i*>(bin),
                         _mm256_mask_blend_epi32(in, spill, _mm256_slli_epi32(_mm512_cvttpd_epi32(r), kCopyShift)));
      // (dot, dot^2) of lanes 2p and 2p+1 in the 128-bit parts p of lo and hi.
      const __m512d dot2 = _mm512_mul_pd(dot, dot);
      const __m512d lo = _mm512_unpacklo_pd(dot, dot2), hi = _mm512_unpackhi_pd(dot, dot2);
      const auto update = [&](int l, __m128d pair) {
        double* h = &hist[bin[l] + l % kCopies].dot;  // one 32-byte load and store per pair
        _mm256_store_pd(
            h, _mm256_add_pd(_mm256_load_pd(h), _mm256_insertf128_pd(_mm256_castpd128_pd256(pair), one_zero, 1)));
      };
      update(0, _mm512_castpd512_pd128(lo));
      update(1, _mm512_castpd512_pd128(hi));
      update(2, _mm512_extractf64x2_pd(lo, 1));
      update(3, _mm512_extractf64x2_pd(hi, 1));
      update(4, _mm512_extractf64x2_pd(lo, 2));
      update(5, _mm512_extractf64x2_pd(hi, 2));
      update(6, _mm512_extractf64x2_pd(lo, 3));
      update(7, _mm512_extractf64x2_pd(hi, 3));
    }
#else
    for (std::uint32_t t0 = t_begin; t0 < t_end; t0 += kLanes) {
      alignas(64) int bin[kLanes];
      alignas(64) double dots[kLanes];
      if (!lanes(ri, ui, x, u, t0, t_min, bin, dots)) continue;  // the whole block out of reach
      for (int l = 0; l < kLanes; ++l) {
        PairBin& h = h_[bin[l] + l % kCopies];
        h.dot += dots[l];
        h.dot2 += dots[l] * dots[l];
        h.count += 1;
      }
    }
#endif
  }

 private:
  // The portable path: bin[l] (times kCopies: the first copy's entry) and
  // dots[l] of block entry t0 + l; false if no lane is in reach.
  bool lanes(const double* ri, const double* ui, const double* const* x, const double* const* u, std::uint32_t t0,
             std::int64_t t_min, int* bin, double* dots) const {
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
      bin[l] = (in ? int(std::min(double(bins_ - 1), std::sqrt(r2) * inv_dr_)) : bins_) * kCopies;
      dots[l] = dot;
      any = any || in;
    }
    return any;
  }

  int bins_;
  double r2max_, inv_dr_;
  std::vector<PairBin> h_;
};

}  // namespace granflow::analysis
