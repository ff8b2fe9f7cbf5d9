// Type-1 non-uniform FFT of real strengths on the periodic unit cell:
//   F(n) = sum_j c_j exp(-2 pi I n . s_j),  |n_m| <= nmax_m,
// for points s_j in fractional coordinates [0, 1)^d. The strengths are
// spread to an oversampled grid (factor >= 2) with the
// exponential-of-semicircle kernel phi(z) = exp(beta (sqrt(1 - z^2) - 1)),
// transformed by FFTW (real to complex, threaded) and divided by the
// kernel's Fourier transform (deconvolution). The kernel width w follows
// from the tolerance: relative l2 error about 10^-(w-1). The points are set
// once (their slab partition and kernel weights are kept), then any number
// of strength sets are transformed at them, in place on one grid.
#pragma once
#include <array>
#include <complex>
#include <cstdint>
#include <memory>
#include <vector>

#include "analysis/huge_buffer.hpp"
#include "vec.hpp"

namespace granflow::analysis {

template <int D>
class Nufft1 {
 public:
  Nufft1(const std::array<int, D>& nmax, double tolerance);
  ~Nufft1();
  Nufft1(const Nufft1&) = delete;
  Nufft1& operator=(const Nufft1&) = delete;

  // Points s_j in fractional coordinates, for the transforms that follow.
  void set_points(const std::vector<Vec<D>>& s);
  // Transforms strengths c_j = c[j * stride] at the points set.
  void transform(const double* c, std::size_t stride);
  // F(n) of the last transform; needs |n_m| <= nmax_m.
  std::complex<double> value(const std::array<int, D>& n) const;

  int kernel_width() const { return w_; }
  const std::array<int, D>& grid() const { return grid_; }

 private:
  void spread(const double* c, std::size_t stride);
  struct Plan;
  // Per point (in slab order): its index, first grid index per axis, weights.
  std::vector<std::uint32_t> members_;
  std::vector<std::array<int, D>> first_;
  HugeBuffer weight_;  // [point][axis][w]
  std::vector<int> slab_start_;
  std::array<int, D> nmax_{}, grid_{};
  int w_ = 0;
  double beta_ = 0;
  std::array<std::vector<double>, D> correction_;  // 2 / (w Phi(n)), index n + nmax
  std::unique_ptr<Plan> plan_;
};

}  // namespace granflow::analysis
