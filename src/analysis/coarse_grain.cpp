#include "analysis/coarse_grain.hpp"

#include <array>
#include <cmath>
#include <vector>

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
  // Cells of half the cut: fewer wasted distance checks. Positions and
  // fields copied in cell order and particles taken in that order, so a
  // cell's neighbours are contiguous and stay cached for the next particle.
  const CellGrid<D> grid(s.box, s.position, cut, 2);
  const auto& order = grid.order();
  std::vector<Vec<D>> x(n), u(n);
  for (std::size_t q = 0; q < n; ++q) {
    x[q] = s.position[order[q]];
    u[q] = s.field[order[q]];
  }
  const double inv_w2 = 1 / (width * width), cut2 = cut * cut;
  struct Sums {
    double rho = 0;
    Vec<D> flux{}, grad{};         // sum Psi_j du_j, sum grad Psi_j
    std::array<double, W> curl{};  // sum grad Psi_j x du_j
  };
  // Cell by cell: each stencil cell is located once for all the particles
  // of the cell; every particle's sums still run in stencil, then cell order.
#pragma omp parallel
  {
    std::vector<Sums> sums;
#pragma omp for schedule(dynamic, 8)
    for (int c = 0; c < grid.cell_count(); ++c) {
      const std::uint32_t q0 = grid.begin(c), nq = grid.end(c) - q0;
      sums.assign(nq, Sums{});
      grid.for_each_stencil_cell(c, false, [&](int b, const Vec<D>& shift) {
        for (std::uint32_t k = 0; k < nq; ++k) {
          Sums& m = sums[k];
          const Vec<D> rs = x[q0 + k] - shift;
          for (std::uint32_t t = grid.begin(b); t < grid.end(b); ++t) {
            const Vec<D> dr = rs - x[t];  // r_i - r_j: grad Psi_j(r_i) = -2 dr / w^2 Psi
            const double r2 = norm2(dr);
            if (!(r2 < cut2)) continue;
            const double psi = std::exp(-r2 * inv_w2);
            const Vec<D> g = dr * (-2 * inv_w2 * psi);
            m.rho += psi;
            m.flux += u[t] * psi;
            m.grad += g;
            const auto cr = cross<D>(g, u[t]);
            for (int a = 0; a < W; ++a) m.curl[a] += cr[a];
          }
        }
      });
      for (std::uint32_t k = 0; k < nq; ++k) {
        const std::size_t i = order[q0 + k];
        const Sums& m = sums[k];
        f.rho[i] = m.rho;
        f.du[i] = m.flux * (1 / m.rho);
        const auto gx = cross<D>(m.grad, m.flux);
        for (int a = 0; a < W; ++a) f.omega[i * W + a] = (m.rho * m.curl[a] - gx[a]) / (m.rho * m.rho);
      }
    }
  }
  return f;
}

template CoarseFields<2> coarse_grain<2>(const Snapshot<2>&, double, double);
template CoarseFields<3> coarse_grain<3>(const Snapshot<3>&, double, double);

}  // namespace granflow::analysis
