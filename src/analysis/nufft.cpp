#include "analysis/nufft.hpp"

#include "analysis/huge_buffer.hpp"

#include <fftw3.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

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

// In place: the real grid's last axis is padded to 2 (M/2 + 1) doubles,
// the complex result overwrites it.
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
Nufft1<D>::Nufft1(const std::array<int, D>& nmax, double tolerance) : nmax_(nmax) {
  if (!(tolerance > 0 && tolerance < 1)) throw std::invalid_argument("Nufft1: tolerance must be in (0, 1)");
  w_ = std::clamp(int(std::ceil(-std::log10(tolerance))) + 1, 2, 16);
  beta_ = 2.30 * w_;  // for oversampling 2 (Barnett, Magland & af Klinteberg 2019)
  for (int m = 0; m < D; ++m) grid_[m] = smooth_size(std::max(2 * (2 * nmax[m] + 1), 2 * w_));
  // Phi(n) = int_{-1}^{1} phi(z) cos(pi n w z / M) dz by Gauss-Legendre;
  // phi(+-1) = e^-beta is below the tolerance, so the kink there is harmless.
  std::vector<double> zq, wq;
  gauss_legendre(3 * w_ + 40, zq, wq);
  for (int m = 0; m < D; ++m) {
    correction_[m].resize(2 * nmax[m] + 1);
    for (int n = -nmax[m]; n <= nmax[m]; ++n) {
      double phi_hat = 0;
      for (std::size_t q = 0; q < zq.size(); ++q)
        phi_hat += wq[q] * std::exp(beta_ * (std::sqrt(1 - zq[q] * zq[q]) - 1)) *
                   std::cos(M_PI * n * w_ * zq[q] / grid_[m]);
      correction_[m][n + nmax[m]] = 2.0 / (w_ * phi_hat);
    }
  }
  plan_ = std::make_unique<Plan>();
  plan_->row = 2 * std::size_t(grid_[D - 1] / 2 + 1);
  plan_->real_size = plan_->row;
  for (int m = 0; m < D - 1; ++m) plan_->real_size *= std::size_t(grid_[m]);
  plan_->complex_size = plan_->real_size / 2;
  std::lock_guard lock(fftw_lock());
  init_fftw_threads();
  plan_->buffer = HugeBuffer(plan_->real_size);
  plan_->real = plan_->buffer.data();
  plan_->spectrum = reinterpret_cast<fftw_complex*>(plan_->real);
  fftw_plan_with_nthreads(omp_get_max_threads());
  plan_->plan = fftw_plan_dft_r2c(D, grid_.data(), plan_->real, plan_->spectrum, FFTW_ESTIMATE);
  if (!plan_->plan) throw std::runtime_error("FFTW: cannot plan the transform");
}

template <int D>
Nufft1<D>::~Nufft1() = default;

template <int D>
void Nufft1<D>::set_points(const std::vector<Vec<D>>& s) {
  const int w = w_;
  const double half = 0.5 * w, beta = beta_;
  // Slabs along axis 0 at least w wide: a point starting in slab b writes
  // only slabs b and b+1, so even slabs (then odd ones) run in parallel.
  // The slab count does not depend on the thread count: same sums, same bits.
  const int m0 = grid_[0];
  int slabs = m0 / w;
  slabs -= slabs % 2;
  if (slabs < 2) slabs = 1;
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
    for (int m = 1; m < D; ++m) k = k * (grid_[m] + w + 1) + int(std::ceil(s[j][m] * grid_[m] - half)) + w;
    key[j] = k;
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (int b = 0; b < slabs; ++b)
    std::sort(members_.begin() + slab_start_[b], members_.begin() + slab_start_[b + 1],
              [&](std::uint32_t i, std::uint32_t j) { return key[i] != key[j] ? key[i] < key[j] : i < j; });
  first_.resize(n);
  weight_ = HugeBuffer(n * D * w);
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n; ++q)
    for (int m = 0; m < D; ++m) {
      const double x = s[members_[q]][m] * grid_[m];
      const int g0 = int(std::ceil(x - half));
      first_[q][m] = g0;
      double* out = weight_.data() + (q * D + m) * w;
      for (int a = 0; a < w; ++a) {
        const double z = (g0 + a - x) / half;
        const double t = 1 - z * z;
        out[a] = t > 0 ? std::exp(beta * (std::sqrt(t) - 1)) : 0.0;
      }
    }
}

template <int D>
void Nufft1<D>::spread(const double* c, std::size_t stride) {
  double* grid = plan_->real;
  const int w = w_, m0 = grid_[0], slabs = int(slab_start_.size()) - 1;
  const std::size_t stride0 = plan_->real_size / m0, row = plan_->row;
#pragma omp parallel for schedule(static)
  for (int i0 = 0; i0 < m0; ++i0) std::fill_n(grid + std::size_t(i0) * stride0, stride0, 0.0);
  for (int parity = 0; parity < std::min(slabs, 2); ++parity) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int b = parity; b < slabs; b += 2) {
      for (std::uint32_t q = slab_start_[b]; q < std::uint32_t(slab_start_[b + 1]); ++q) {
        const std::array<int, D>& g0 = first_[q];
        const double* wt0 = weight_.data() + q * D * w;
        const double* wt1 = wt0 + w;
        const double cj = c[members_[q] * stride];
        // Wrapped grid indices without division: g0 + a lies in [-w, M + w).
        const auto wrap = [](int i, int m) { return i < 0 ? i + m : (i >= m ? i - m : i); };
        for (int a = 0; a < w; ++a) {
          const double v0 = cj * wt0[a];
          double* slab = grid + std::size_t(wrap(g0[0] + a, m0)) * stride0;
          if constexpr (D == 2) {
            const int m1 = grid_[1];
            for (int b1 = 0; b1 < w; ++b1) slab[wrap(g0[1] + b1, m1)] += v0 * wt1[b1];
          } else {
            const double* wt2 = wt1 + w;
            const int m1 = grid_[1], m2 = grid_[2];
            const bool contiguous = g0[2] >= 0 && g0[2] + w <= m2;
            for (int b1 = 0; b1 < w; ++b1) {
              const double v1 = v0 * wt1[b1];
              double* r = slab + std::size_t(wrap(g0[1] + b1, m1)) * row;
              if (contiguous) {
                r += g0[2];
                for (int b2 = 0; b2 < w; ++b2) r[b2] += v1 * wt2[b2];
              } else {
                for (int b2 = 0; b2 < w; ++b2) r[wrap(g0[2] + b2, m2)] += v1 * wt2[b2];
              }
            }
          }
        }
      }
    }
  }
}

template <int D>
void Nufft1<D>::transform(const double* c, std::size_t stride) {
  if (members_.empty() && slab_start_.empty()) throw std::logic_error("Nufft1: set_points before transform");
  spread(c, stride);
  fftw_execute(plan_->plan);
}

template <int D>
std::complex<double> Nufft1<D>::value(const std::array<int, D>& n_in) const {
  std::array<int, D> n = n_in;
  const bool conjugate = n[D - 1] < 0;  // real input: F(-n) = conj F(n)
  if (conjugate)
    for (int& v : n) v = -v;
  std::size_t index = 0;
  double corr = 1;
  for (int m = 0; m < D; ++m) {
    const int i = m == D - 1 ? n[m] : ((n[m] % grid_[m]) + grid_[m]) % grid_[m];
    index = m == D - 1 ? index * (grid_[m] / 2 + 1) + i : index * grid_[m] + i;
    corr *= correction_[m][n[m] + nmax_[m]];
  }
  const std::complex<double> v(plan_->spectrum[index][0], plan_->spectrum[index][1]);
  return (conjugate ? std::conj(v) : v) * corr;
}

template class Nufft1<2>;
template class Nufft1<3>;

}  // namespace granflow::analysis
