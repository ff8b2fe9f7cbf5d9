#include "analysis/nufft.hpp"

#include "analysis/huge_buffer.hpp"

#include <fftw3.h>
#ifdef __AVX512F__
#include <immintrin.h>
#endif
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <type_traits>

namespace granflow::analysis {

namespace {

// FFTW planning is not thread safe and the thread set-up is global: one lock.
std::mutex& fftw_lock() {
  static std::mutex m;
  return m;
}

void init_fftw_threads() {
  static const bool ok = fftw_init_threads() != 0;
  if (!ok) throw std::runtime_error("FFTW: fftw_init_threads failed");
}

// Smallest 2^a 3^b 5^c 7^d >= n (sizes FFTW transforms fastest).
int smooth_size(int n) {
  for (int m = std::max(n, 1);; ++m) {
    int r = m;
    for (int p : {2, 3, 5, 7})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the recurrence).
void gauss_legendre(int q, std::vector<double>& x, std::vector<double>& w) {
  x.resize(q);
  w.resize(q);
  for (int i = 0; i < q; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (q + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= q; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = q * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

}  // namespace

// In place: the real grid's rows (last axis) are padded to a whole number
// of 64-byte lines, at least 2 (M/2 + 1) doubles for the complex result
// that overwrites them and long enough for the spreading (which writes
// whole aligned vectors into a ghost region past M, folded back after).
template <int D>
struct Nufft1<D>::Plan {
  HugeBuffer buffer;
  fftw_complex* spectrum = nullptr;  // = buffer
  double* real = nullptr;            // = buffer
  fftw_plan plan = nullptr;
  std::size_t real_size = 0, complex_size = 0, row = 0;  // row: padded last-axis length
  ~Plan() {
    std::lock_guard lock(fftw_lock());
    if (plan) fftw_destroy_plan(plan);
  }
};

template <int D>
Nufft1<D>::Nufft1(const std::array<int, D>& nmax, double tolerance, int sets) : nmax_(nmax), sets_(sets) {
  if (!(tolerance > 0 && tolerance < 1)) throw std::invalid_argument("Nufft1: tolerance must be in (0, 1)");
  if (sets < 1 || sets > 3) throw std::invalid_argument("Nufft1: 1 to 3 strength sets");
  // Width and beta for upsampling sigma (Barnett, Magland & af Klinteberg 2019, FINUFFT's choice).
  const double sigma = kUpsampling;
  w_ = std::clamp(int(std::ceil(-std::log(tolerance) / (M_PI * std::sqrt(1 - 1 / sigma)))), 2, 16);
  beta_ = 0.97 * M_PI * (1 - 0.5 / sigma) * w_;
  for (int m = 0; m < D; ++m) grid_[m] = smooth_size(std::max(int(std::ceil(sigma * (2 * nmax[m] + 1))), 2 * w_));
  // Phi(n) = int_{-1}^{1} phi(z) cos(pi n w z / M) dz by Gauss-Legendre;
  // phi(+-1) = e^-beta is below the tolerance, so the kink there is harmless.
  std::vector<double> zq, wq;
  gauss_legendre(3 * w_ + 40, zq, wq);
  for (int m = 0; m < D; ++m) {
    correction_[m].resize(2 * nmax[m] + 1);
    for (int n = -nmax[m]; n <= nmax[m]; ++n) {
      double phi_hat = 0;
      for (std::size_t q = 0; q < zq.size(); ++q)
        phi_hat +=
            wq[q] * std::exp(beta_ * (std::sqrt(1 - zq[q] * zq[q]) - 1)) * std::cos(M_PI * n * w_ * zq[q] / grid_[m]);
      correction_[m][n + nmax[m]] = 2.0 / (w_ * phi_hat);
    }
  }
  plan_ = std::make_unique<Plan>();
  const int ml = grid_[D - 1];
  const auto up8 = [](int n) { return (n + 7) / 8 * 8; };
  plan_->row = std::size_t(std::max(up8(2 * (ml / 2 + 1)), (ml - 1) / 8 * 8 + up8(w_ + 7)));
  plan_->real_size = plan_->row;
  for (int m = 0; m < D - 1; ++m) plan_->real_size *= std::size_t(grid_[m]);
  plan_->complex_size = plan_->real_size / 2;
  std::array<int, D> real_embed = grid_, complex_embed = grid_;
  real_embed[D - 1] = int(plan_->row);
  complex_embed[D - 1] = int(plan_->row / 2);
  std::lock_guard lock(fftw_lock());
  init_fftw_threads();
  plan_->buffer = HugeBuffer(plan_->real_size * sets);
  plan_->real = plan_->buffer.data();
  plan_->spectrum = reinterpret_cast<fftw_complex*>(plan_->real);
  fftw_plan_with_nthreads(omp_get_max_threads());
  plan_->plan =
      fftw_plan_many_dft_r2c(D, grid_.data(), sets, plan_->real, real_embed.data(), 1, int(plan_->real_size),
                             plan_->spectrum, complex_embed.data(), 1, int(plan_->complex_size), FFTW_ESTIMATE);
  if (!plan_->plan) throw std::runtime_error("FFTW: cannot plan the transform");
}

template <int D>
Nufft1<D>::~Nufft1() = default;

// Slabs along axis 0 at least w/2 wide, their number a multiple of 3: a
// point starting in slab b writes only slabs b, b+1, b+2 (cyclically), so
// the slabs of one colour b mod 3 run in parallel, the colours in turn.
// The slabs do not depend on the thread count: same sums, same bits.
namespace {
int slab_count(int m0, int w) {
  const int slabs = m0 / ((w + 1) / 2);
  return slabs >= 3 ? slabs - slabs % 3 : 1;
}
}  // namespace

template <int D>
void Nufft1<D>::set_points(const std::vector<Vec<D>>& s) {
  const double half = 0.5 * w_;
  const int m0 = grid_[0], slabs = slab_count(m0, w_);
  const std::size_t n = s.size();
  std::vector<int> slab(n);
  slab_start_.assign(slabs + 1, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const int g0 = int(std::ceil(s[j][0] * m0 - half));
    const int start0 = ((g0 % m0) + m0) % m0;
    slab[j] = std::min(slabs - 1, int(std::int64_t(start0) * slabs / m0));
    ++slab_start_[slab[j] + 1];
  }
  for (int b = 0; b < slabs; ++b) slab_start_[b + 1] += slab_start_[b];
  members_.resize(n);
  std::vector<int> next(slab_start_.begin(), slab_start_.end() - 1);
  for (std::size_t j = 0; j < n; ++j) members_[next[slab[j]]++] = std::uint32_t(j);
  // Within a slab, in order of the first grid row they write (axes 1, 2):
  // consecutive points then update overlapping rows, which stay in cache.
  std::vector<std::int64_t> key(n);
  for (std::size_t j = 0; j < n; ++j) {
    std::int64_t k = 0;
    for (int m = 1; m < D; ++m) k = k * (grid_[m] + w_ + 1) + int(std::ceil(s[j][m] * grid_[m] - half)) + w_;
    key[j] = k;
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (int b = 0; b < slabs; ++b)
    std::sort(members_.begin() + slab_start_[b], members_.begin() + slab_start_[b + 1],
              [&](std::uint32_t i, std::uint32_t j) { return key[i] != key[j] ? key[i] < key[j] : i < j; });
  scaled_.resize(n);
  for (std::size_t q = 0; q < n; ++q)
    for (int m = 0; m < D; ++m) scaled_[q][m] = s[members_[q]][m] * grid_[m];
}

template <int D>
template <int W, int S>
void Nufft1<D>::spread(const double* c, std::size_t stride) {
  double* grid = plan_->real;
  const int m0 = grid_[0], ml = grid_[D - 1], slabs = int(slab_start_.size()) - 1;
  const std::size_t set_size = plan_->real_size, stride0 = set_size / m0, row = plan_->row;
  const double half = 0.5 * W, beta = beta_;
  const std::size_t rows = S * set_size / row;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < S * m0; ++i) std::fill_n(grid + std::size_t(i) * stride0, stride0, 0.0);
  const int colours = slabs >= 3 ? 3 : 1;
  for (int colour = 0; colour < colours; ++colour) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int b = colour; b < slabs; b += colours) {
      for (std::uint32_t q = slab_start_[b]; q < std::uint32_t(slab_start_[b + 1]); ++q) {
        const Vec<D>& x = scaled_[q];
        int g0[D];
        double wt[D][W];
        for (int m = 0; m < D; ++m) {
          g0[m] = int(std::ceil(x[m] - half));
          for (int a = 0; a < W; ++a) {
            const double z = (g0[m] + a - x[m]) / half;
            const double t = 1 - z * z;
            wt[m][a] = t > 0 ? std::exp(beta * (std::sqrt(t) - 1)) : 0.0;
          }
        }
        // Along the last axis the point writes [g, g + W) with g in [0, M)
        // (the ghost region past M takes the wrap), as kVectors whole
        // aligned vectors from the line of g: the weights times each set's
        // strength, shifted to g's place in the line, zeros around. Aligned
        // whole-vector updates let the next point's loads of the same lines
        // be forwarded from the stores.
        constexpr int kVec = 8, kVectors = (W + kVec - 1 + kVec - 1) / kVec;
        const int g = g0[D - 1] < 0 ? g0[D - 1] + ml : g0[D - 1];
        const int shift = g % kVec;
        const std::size_t line = std::size_t(g - shift);
        alignas(64) double last[S][kVectors * kVec] = {};
        for (int k = 0; k < S; ++k) {
          const double ck = c[members_[q] * stride + k];
          for (int a = 0; a < W; ++a) last[k][shift + a] = ck * wt[D - 1][a];
        }
        // Wrapped grid indices without division: g0 + a lies in [-w, M + w).
        const auto wrap = [](int i, int m) { return i < 0 ? i + m : (i >= m ? i - m : i); };
        // Adds v * last[k] to the row at offset `at` of every set.
        const auto add_row = [&](std::size_t at, double v) {
          for (int k = 0; k < S; ++k) {
            double* r = grid + k * set_size + at + line;
#ifdef __AVX512F__
            const __m512d vv = _mm512_set1_pd(v);
            for (int a = 0; a < kVectors * kVec; a += kVec)
              _mm512_store_pd(r + a, _mm512_fmadd_pd(vv, _mm512_load_pd(&last[k][a]), _mm512_load_pd(r + a)));
#else
            for (int a = 0; a < kVectors * kVec; ++a) r[a] += v * last[k][a];
#endif
          }
        };
        for (int a = 0; a < W; ++a) {
          const std::size_t at0 = std::size_t(wrap(g0[0] + a, m0)) * stride0;
          if constexpr (D == 2) {
            add_row(at0, wt[0][a]);
          } else {
            const int m1 = grid_[1];
            for (int b1 = 0; b1 < W; ++b1) add_row(at0 + std::size_t(wrap(g0[1] + b1, m1)) * row, wt[0][a] * wt[1][b1]);
          }
        }
      }
    }
  }
  // Fold the ghost region back onto the row's start (the padding past it is
  // scratch until the transform writes the result there).
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < rows; ++i) {
    double* r = grid + i * row;
    for (int a = 0; a < W; ++a) r[a] += r[ml + a];
  }
}

namespace {
// Calls f(integral_constant<int, W>, integral_constant<int, S>) for the
// runtime width w in [2, 16] and set count s in [1, 3].
template <int W, class F>
void with_width(int w, int s, F&& f) {
  if constexpr (W <= 16) {
    if (w != W) return with_width<W + 1>(w, s, f);
    if (s == 1)
      f(std::integral_constant<int, W>{}, std::integral_constant<int, 1>{});
    else if (s == 2)
      f(std::integral_constant<int, W>{}, std::integral_constant<int, 2>{});
    else
      f(std::integral_constant<int, W>{}, std::integral_constant<int, 3>{});
  }
}
}  // namespace

template <int D>
void Nufft1<D>::transform(const double* c, std::size_t stride) {
  if (scaled_.empty() && slab_start_.empty()) throw std::logic_error("Nufft1: set_points before transform");
  with_width<2>(w_, sets_, [&](auto w, auto s) { spread<decltype(w)::value, decltype(s)::value>(c, stride); });
  fftw_execute(plan_->plan);
}

template <int D>
std::complex<double> Nufft1<D>::value(int k, const std::array<int, D>& n_in) const {
  std::array<int, D> n = n_in;
  const bool conjugate = n[D - 1] < 0;  // real input: F(-n) = conj F(n)
  if (conjugate)
    for (int& v : n) v = -v;
  std::size_t index = std::size_t(k) * plan_->complex_size;
  std::size_t offset = 0;
  double corr = 1;
  for (int m = 0; m < D; ++m) {
    const int i = n[m] < 0 && m < D - 1 ? n[m] + grid_[m] : n[m];  // |n_m| <= nmax_m < M_m
    offset = m == D - 1 ? offset * (plan_->row / 2) + i : offset * grid_[m] + i;
    corr *= correction_[m][n[m] + nmax_[m]];
  }
  index += offset;
  const std::complex<double> v(plan_->spectrum[index][0], plan_->spectrum[index][1]);
  return (conjugate ? std::conj(v) : v) * corr;
}

template class Nufft1<2>;
template class Nufft1<3>;

}  // namespace granflow::analysis
