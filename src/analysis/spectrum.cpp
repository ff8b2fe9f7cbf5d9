#include "analysis/spectrum.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include "analysis/nufft.hpp"

namespace granflow::analysis {

template <int D>
ShellWavevectors<D> shell_wavevectors(const Box<D>& box, int shells) {
  ShellWavevectors<D> out;
  out.shells = shells;
  const double t = box.offset / box.L;  // |k|/dk = |(n1, n2 - t n1, n3)|
  const double q_hi = shells + 0.5;
  const int n1max = int(std::floor(q_hi));
  out.nmax.fill(0);
  std::array<int, D> n{};
  const int n3max = D == 3 ? n1max : 0;
  for (int n3 = -n3max; n3 <= n3max; ++n3)
    for (int n1 = -n1max; n1 <= n1max; ++n1) {
      const double centre = t * n1;
      for (int n2 = int(std::floor(centre - q_hi)); n2 <= int(std::ceil(centre + q_hi)); ++n2) {
        const double y = n2 - centre;
        const double q = std::sqrt(double(n1) * n1 + y * y + double(n3) * n3);
        const int m = int(std::floor(q + 0.5));
        if (m < 1 || m > shells) continue;
        n[0] = n1;
        n[1] = n2;
        if constexpr (D == 3) n[2] = n3;
        out.n.push_back(n);
        out.shell.push_back(m - 1);
        out.q.push_back(q);
        for (int a = 0; a < D; ++a) out.nmax[a] = std::max(out.nmax[a], std::abs(n[a]));
      }
    }
  return out;
}

template <int D>
std::vector<double> mode_power_direct(const Snapshot<D>& s, const ShellWavevectors<D>& k) {
  const std::size_t nk = k.n.size(), np = s.size();
  const int threads = omp_get_max_threads();
  // Per thread: du_hat of every wavevector and component, summed in thread order.
  std::vector<std::vector<std::complex<double>>> partial(threads);
#pragma omp parallel num_threads(threads)
  {
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
    auto& acc = partial[tid];
    acc.assign(nk * D, 0.0);
    std::array<std::vector<std::complex<double>>, D> phase;  // exp(-2 pi I n s_m), n = -nmax..nmax
    for (std::size_t i = np * tid / nt; i < np * (tid + 1) / nt; ++i) {
      const Vec<D> f = s.box.fractional(s.position[i]);
      for (int m = 0; m < D; ++m) {
        phase[m].resize(2 * k.nmax[m] + 1);
        for (int n = -k.nmax[m]; n <= k.nmax[m]; ++n) phase[m][n + k.nmax[m]] = std::polar(1.0, -2 * M_PI * n * f[m]);
      }
      for (std::size_t q = 0; q < nk; ++q) {
        std::complex<double> p = phase[0][k.n[q][0] + k.nmax[0]];
        for (int m = 1; m < D; ++m) p *= phase[m][k.n[q][m] + k.nmax[m]];
        for (int a = 0; a < D; ++a) acc[q * D + a] += s.field[i][a] * p;
      }
    }
  }
  std::vector<double> power(nk, 0.0);
  for (std::size_t q = 0; q < nk; ++q)
    for (int a = 0; a < D; ++a) {
      std::complex<double> sum = 0;
      for (const auto& acc : partial)
        if (!acc.empty()) sum += acc[q * D + a];
      power[q] += std::norm(sum);
    }
  return power;
}

template <int D>
std::vector<double> mode_power_fast(const Snapshot<D>& s, const ShellWavevectors<D>& k, double tolerance) {
  Nufft1<D> nufft(k.nmax, tolerance, D);  // the D components in one transform
  std::vector<Vec<D>> frac(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) frac[i] = s.box.fractional(s.position[i]);
  nufft.set_points(frac);
  std::vector<double> component(s.size() * D);
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int a = 0; a < D; ++a) component[i * D + a] = s.field[i][a];
  nufft.transform(component.data(), D);
  std::vector<double> power(k.n.size(), 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < k.n.size(); ++q)
    for (int a = 0; a < D; ++a) power[q] += std::norm(nufft.value(a, k.n[q]));
  return power;
}

template <int D>
ShellSums shell_sums(const Snapshot<D>& s, const ShellWavevectors<D>& k, const std::vector<double>& power) {
  const double rho0 = double(s.size()) / s.box.volume();  // m = 1
  ShellSums out;
  out.e_sum.assign(k.shells, 0.0);
  out.count.assign(k.shells, 0);
  out.q_sum.assign(k.shells, 0.0);
  out.bin_count.assign(std::size_t(k.shells) * kShellBins, 0);
  out.bin_q_sum.assign(std::size_t(k.shells) * kShellBins, 0.0);
  for (std::size_t q = 0; q < k.n.size(); ++q) {
    const int m = k.shell[q];
    out.e_sum[m] += 0.5 * rho0 * power[q];
    ++out.count[m];
    out.q_sum[m] += k.q[q];
    const int bin = std::clamp(int((k.q[q] - (m + 0.5)) * kShellBins), 0, kShellBins - 1);
    ++out.bin_count[std::size_t(m) * kShellBins + bin];
    out.bin_q_sum[std::size_t(m) * kShellBins + bin] += k.q[q];
  }
  return out;
}

template ShellWavevectors<2> shell_wavevectors<2>(const Box<2>&, int);
template ShellWavevectors<3> shell_wavevectors<3>(const Box<3>&, int);
template std::vector<double> mode_power_direct<2>(const Snapshot<2>&, const ShellWavevectors<2>&);
template std::vector<double> mode_power_direct<3>(const Snapshot<3>&, const ShellWavevectors<3>&);
template std::vector<double> mode_power_fast<2>(const Snapshot<2>&, const ShellWavevectors<2>&, double);
template std::vector<double> mode_power_fast<3>(const Snapshot<3>&, const ShellWavevectors<3>&, double);
template ShellSums shell_sums<2>(const Snapshot<2>&, const ShellWavevectors<2>&, const std::vector<double>&);
template ShellSums shell_sums<3>(const Snapshot<3>&, const ShellWavevectors<3>&, const std::vector<double>&);

}  // namespace granflow::analysis
