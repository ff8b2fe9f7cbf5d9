// Type-1 non-uniform FFT of real strengths on the periodic unit cell:
//   F(n) = sum_j c_j exp(-2 pi I n . s_j),  |n_m| <= nmax_m,
// for points s_j in fractional coordinates [0, 1)^d. Several strength sets
// (the components of a field) are spread together, each to its own
// oversampled grid (factor kUpsampling), with the exponential-of-semicircle
// kernel phi(z) = exp(beta (sqrt(1 - z^2) - 1)), whose weights are
// evaluated once per point and axis for all the sets; transformed by FFTW
// (real to complex, in place, threaded, all sets in one plan) and divided
// by the kernel's Fourier transform (deconvolution). Kernel width and beta
// follow from the tolerance and the upsampling (Barnett, Magland & af
// Klinteberg 2019): relative l2 error about the tolerance. A small
// upsampling keeps the grids (their first touch is costly on VMs) and the
// FFTs small at the price of a wider kernel.
#pragma once
#include <array>
#include <complex>
#include <cstdint>
#include <memory>
#include <vector>

#include "analysis/huge_buffer.hpp"
#include "vec.hpp"

namespace granflow::analysis {

inline constexpr double kUpsampling = 1.5;

template <int D>
class Nufft1 {
 public:
  // sets: the number of strength sets transformed together.
  Nufft1(const std::array<int, D>& nmax, double tolerance, int sets = 1);
  ~Nufft1();
  Nufft1(const Nufft1&) = delete;
  Nufft1& operator=(const Nufft1&) = delete;

  // Points s_j in fractional coordinates, for the transforms that follow.
  void set_points(const std::vector<Vec<D>>& s);
  // Transforms the strength sets k < sets, c_j of set k = c[j * stride + k],
  // at the points set.
  void transform(const double* c, std::size_t stride);
  // F(n) of set k of the last transform; needs |n_m| <= nmax_m.
  std::complex<double> value(int k, const std::array<int, D>& n) const;

  int kernel_width() const { return w_; }
  const std::array<int, D>& grid() const { return grid_; }

 private:
  template <int W, int S>
  void spread(const double* c, std::size_t stride);
  struct Plan;
  // Per point (in slab order): its index and position in grid units.
  std::vector<std::uint32_t> members_;
  std::vector<Vec<D>> scaled_;
  std::vector<int> slab_start_;
  std::array<int, D> nmax_{}, grid_{};
  int w_ = 0, sets_ = 1;
  double beta_ = 0;
  std::array<std::vector<double>, D> correction_;  // 2 / (w Phi(n)), index n + nmax
  std::unique_ptr<Plan> plan_;
};

}  // namespace granflow::analysis
