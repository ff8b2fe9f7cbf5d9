// Energy spectrum on the Lees-Edwards reciprocal lattice (docs/physics.md 5):
// du_hat(k) = sum_i du_i exp(-I k . r_i) for k = sum_m n_m b_m, where
// k . r = 2 pi n . s with s the fractional coordinates; e(k) =
// (rho_0 / 2) |du_hat(k)|^2; shell m >= 1 holds (m - 1/2) dk <= |k| <
// (m + 1/2) dk with dk = 2 pi / L.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "analysis/snapshot.hpp"

namespace granflow::analysis {

// The wavevectors of shells 1..shells of one sheared box.
template <int D>
struct ShellWavevectors {
  std::vector<std::array<int, D>> n;  // lattice indices
  std::vector<int> shell;             // shell index m - 1
  std::vector<double> q;              // |k| / dk
  std::array<int, D> nmax{};          // largest |n_m| used
  int shells = 0;
};

template <int D>
ShellWavevectors<D> shell_wavevectors(const Box<D>& box, int shells);

// sum over components of |du_hat|^2 at every wavevector: the reference
// direct sum over particles, and the type-1 NUFFT fast path.
template <int D>
std::vector<double> mode_power_direct(const Snapshot<D>& s, const ShellWavevectors<D>& k);
template <int D>
std::vector<double> mode_power_fast(const Snapshot<D>& s, const ShellWavevectors<D>& k, double tolerance);

// Bins of |k| per shell: shell m spans [m - 1/2, m + 1/2) dk in this many.
constexpr int kShellBins = 32;

// Raw shell sums of one snapshot: sum of e over each shell's wavevectors
// and their number (it depends on the offset), the sum of q = |k| / dk,
// and a histogram of q (count and sum of q per bin, [shell * kShellBins +
// bin]) from which the shell average of any power of |k| follows to ~1e-5.
struct ShellSums {
  std::vector<double> e_sum;
  std::vector<std::int64_t> count;
  std::vector<double> q_sum;
  std::vector<std::int64_t> bin_count;
  std::vector<double> bin_q_sum;
};

template <int D>
ShellSums shell_sums(const Snapshot<D>& s, const ShellWavevectors<D>& k, const std::vector<double>& power);

// Shell count for wavenumbers up to k_max in a box of side L.
inline int shell_count(double k_max, double L) { return int(std::floor(k_max * L / (2 * M_PI) + 1e-9)); }

}  // namespace granflow::analysis
