#include "analysis/coarse_grain.hpp"

#include <array>
#include <cmath>

#include "analysis/cell_grid.hpp"

namespace granflow::analysis {

namespace {

// a x b: three components in 3D, the z component in 2D.
template <int D>
std::array<double, kOmegaComponents<D>> cross(const Vec<D>& a, const Vec<D>& b) {
  if constexpr (D == 3) return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  else return {a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

template <int D>
CoarseFields<D> coarse_grain(const Snapshot<D>& s, double width, double cut) {
  constexpr int W = kOmegaComponents<D>;
  const std::size_t n = s.size();
  CoarseFields<D> f;
  f.rho.resize(n);
  f.du.resize(n);
  f.omega.resize(n * W);
  const CellGrid<D> grid(s.box, s.position, cut);
  const double inv_w2 = 1 / (width * width);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    double rho = 0;
    Vec<D> flux{}, grad{};                 // sum Psi_j du_j, sum grad Psi_j
    std::array<double, W> curl{};          // sum grad Psi_j x du_j
    grid.for_each_neighbour(s.position, i, [&](std::uint32_t j, const Vec<D>& dr) {
      // dr = r_i - r_j, so grad Psi_j(r_i) = -2 dr / w^2 Psi.
      const double psi = std::exp(-norm2(dr) * inv_w2);
      const Vec<D> g = dr * (-2 * inv_w2 * psi);
      rho += psi;
      flux += s.field[j] * psi;
      grad += g;
      const auto c = cross<D>(g, s.field[j]);
      for (int a = 0; a < W; ++a) curl[a] += c[a];
    });
    f.rho[i] = rho;
    f.du[i] = flux * (1 / rho);
    const auto gx = cross<D>(grad, flux);
    for (int a = 0; a < W; ++a) f.omega[i * W + a] = (rho * curl[a] - gx[a]) / (rho * rho);
  }
  return f;
}

template CoarseFields<2> coarse_grain<2>(const Snapshot<2>&, double, double);
template CoarseFields<3> coarse_grain<3>(const Snapshot<3>&, double, double);

}  // namespace granflow::analysis
