#include "analysis/coarse_grain.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "analysis/cell_grid.hpp"
#include "analysis/simd_exp.hpp"

namespace granflow::analysis {

namespace {

// a x b: three components in 3D, the z component in 2D.
template <int D>
std::array<double, kOmegaComponents<D>> cross(const Vec<D>& a, const Vec<D>& b) {
  if constexpr (D == 3)
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  else
    return {a[0] * b[1] - a[1] * b[0]};
}

}  // namespace

namespace {

// The per-particle outputs, sized for n particles.
template <int D>
CoarseFields<D> sized_fields(std::size_t n) {
  CoarseFields<D> f;
  f.rho.resize(n);
  f.du.resize(n);
  f.omega.resize(n * kOmegaComponents<D>);
  return f;
}

}  // namespace

#ifdef __AVX512F__
// Eight lanes at once: positions and fields in cell order as flat arrays,
// each cell padded to whole vectors with far-away points (never within the
// cut, zero field). Each particle's sums run over its stencil cells in
// stencil order, per lane, then over the lanes: a fixed order, so the same
// bits for any thread count.
template <int D>
CoarseFields<D> coarse_grain(const Snapshot<D>& s, double width, double cut) {
  constexpr int W = kOmegaComponents<D>, kVec = 8;
  const std::size_t n = s.size();
  CoarseFields<D> f = sized_fields<D>(n);
  const CellGrid<D> grid(s.box, s.position, cut, 2);
  const int cells = grid.cell_count();
  std::vector<std::uint32_t> first(cells + 1, 0);
  for (int c = 0; c < cells; ++c) first[c + 1] = first[c] + (grid.end(c) - grid.begin(c) + kVec - 1) / kVec * kVec;
  std::array<std::vector<double>, D> x, u;
  for (int a = 0; a < D; ++a) {
    x[a].assign(first[cells], 1e30);
    u[a].assign(first[cells], 0.0);
  }
  for (int c = 0; c < cells; ++c)
    for (std::uint32_t k = 0; k < grid.end(c) - grid.begin(c); ++k)
      for (int a = 0; a < D; ++a) {
        x[a][first[c] + k] = s.position[grid.order()[grid.begin(c) + k]][a];
        u[a][first[c] + k] = s.field[grid.order()[grid.begin(c) + k]][a];
      }
  const double inv_w2 = 1 / (width * width), cut2 = cut * cut;
#pragma omp parallel
  {
    std::vector<std::pair<int, Vec<D>>> stencil;
#pragma omp for schedule(dynamic, 8)
    for (int c = 0; c < cells; ++c) {
      stencil.clear();
      grid.for_each_stencil_cell(c, false, [&](int b, const Vec<D>& shift) { stencil.emplace_back(b, shift); });
      for (std::uint32_t k = 0; k < grid.end(c) - grid.begin(c); ++k) {
        const std::uint32_t qi = first[c] + k;
        __m512d rho = _mm512_setzero_pd(), flux[D], grad[D], curl[W];
        for (int a = 0; a < D; ++a) flux[a] = grad[a] = _mm512_setzero_pd();
        for (int a = 0; a < W; ++a) curl[a] = _mm512_setzero_pd();
        for (const auto& [b, shift] : stencil) {
          __m512d ri[D];
          for (int a = 0; a < D; ++a) ri[a] = _mm512_set1_pd(x[a][qi] - shift[a]);
          for (std::uint32_t t = first[b]; t < first[b + 1]; t += kVec) {
            __m512d dr[D], uj[D], r2 = _mm512_setzero_pd();
            for (int a = 0; a < D; ++a) {
              dr[a] = _mm512_sub_pd(ri[a], _mm512_loadu_pd(x[a].data() + t));  // r_i - r_j
              r2 = _mm512_add_pd(r2, _mm512_mul_pd(dr[a], dr[a]));
            }
            const __mmask8 in = _mm512_cmp_pd_mask(r2, _mm512_set1_pd(cut2), _CMP_LT_OQ);
            if (in == 0) continue;
            for (int a = 0; a < D; ++a) uj[a] = _mm512_loadu_pd(u[a].data() + t);
            // Out-of-cut lanes: exp(0), then zeroed.
            const __m512d arg = _mm512_maskz_mul_pd(in, r2, _mm512_set1_pd(-inv_w2));
            const __m512d psi = _mm512_maskz_mov_pd(in, exp_pd(arg));
            const __m512d gs = _mm512_mul_pd(psi, _mm512_set1_pd(-2 * inv_w2));  // grad Psi_j(r_i) = -2 dr / w^2 Psi
            __m512d g[D];
            for (int a = 0; a < D; ++a) g[a] = _mm512_mul_pd(dr[a], gs);
            rho = _mm512_add_pd(rho, psi);
            for (int a = 0; a < D; ++a) {
              flux[a] = _mm512_add_pd(flux[a], _mm512_mul_pd(uj[a], psi));
              grad[a] = _mm512_add_pd(grad[a], g[a]);
            }
            if constexpr (D == 3) {
              for (int a = 0; a < 3; ++a) {
                const int p = (a + 1) % 3, q = (a + 2) % 3;
                curl[a] = _mm512_add_pd(curl[a], _mm512_sub_pd(_mm512_mul_pd(g[p], uj[q]), _mm512_mul_pd(g[q], uj[p])));
              }
            } else {
              curl[0] = _mm512_add_pd(curl[0], _mm512_sub_pd(_mm512_mul_pd(g[0], uj[1]), _mm512_mul_pd(g[1], uj[0])));
            }
          }
        }
        const std::size_t i = grid.order()[grid.begin(c) + k];
        const double rho_i = _mm512_reduce_add_pd(rho);
        Vec<D> flux_i, grad_i;
        for (int a = 0; a < D; ++a) {
          flux_i[a] = _mm512_reduce_add_pd(flux[a]);
          grad_i[a] = _mm512_reduce_add_pd(grad[a]);
        }
        f.rho[i] = rho_i;
        f.du[i] = flux_i * (1 / rho_i);
        const auto gx = cross<D>(grad_i, flux_i);
        for (int a = 0; a < W; ++a)
          f.omega[i * W + a] = (rho_i * _mm512_reduce_add_pd(curl[a]) - gx[a]) / (rho_i * rho_i);
      }
    }
  }
  return f;
}
#else
template <int D>
CoarseFields<D> coarse_grain(const Snapshot<D>& s, double width, double cut) {
  constexpr int W = kOmegaComponents<D>;
  const std::size_t n = s.size();
  CoarseFields<D> f = sized_fields<D>(n);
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

#endif

template CoarseFields<2> coarse_grain<2>(const Snapshot<2>&, double, double);
template CoarseFields<3> coarse_grain<3>(const Snapshot<3>&, double, double);

}  // namespace granflow::analysis
