#include "analysis/correlation.hpp"

#include <omp.h>

#include <cmath>
#include <limits>

#include "analysis/cell_grid.hpp"

namespace granflow::analysis {

void PairSums::add(const PairSums& o) {
  if (dot_sum.empty()) {
    *this = o;
    return;
  }
  for (std::size_t b = 0; b < dot_sum.size(); ++b) {
    dot_sum[b] += o.dot_sum[b];
    dot2_sum[b] += o.dot2_sum[b];
    count[b] += o.count[b];
  }
  u2_sum += o.u2_sum;
  particles += o.particles;
}

template <int D>
PairSums pair_sums(const Snapshot<D>& s, double r_max, double dr) {
  const int bins = int(std::ceil(r_max / dr - 1e-9));
  // Small cells (a sixth of the reach): fewer wasted distance checks.
  const CellGrid<D> grid(s.box, s.position, r_max, 6);
  // Positions and fields in cell order, as flat arrays the inner loop streams.
  const auto& order = grid.order();
  const std::size_t n = s.size();
  std::vector<double> x(n * D), u(n * D);
  for (std::size_t q = 0; q < n; ++q)
    for (int a = 0; a < D; ++a) {
      x[a * n + q] = s.position[order[q]][a];
      u[a * n + q] = s.field[order[q]][a];
    }
  const double r2max = r_max * r_max, inv_dr = 1 / dr;
  const int threads = omp_get_max_threads();
  std::vector<PairSums> part(threads);
#pragma omp parallel num_threads(threads)
  {
    PairSums& p = part[omp_get_thread_num()];
    p.dot_sum.assign(bins, 0.0);
    p.dot2_sum.assign(bins, 0.0);
    p.count.assign(bins, 0);
    const auto visit = [&](std::uint32_t q, std::uint32_t q_begin, std::uint32_t q_end, const Vec<D>& shift) {
      double ri[D], ui[D];
      for (int a = 0; a < D; ++a) {
        ri[a] = x[a * n + q] - shift[a];
        ui[a] = u[a * n + q];
      }
      for (std::uint32_t t = q_begin; t < q_end; ++t) {
        double r2 = 0, dot = 0;
        for (int a = 0; a < D; ++a) {
          const double d = ri[a] - x[a * n + t];
          r2 += d * d;
          dot += ui[a] * u[a * n + t];
        }
        if (r2 >= r2max) continue;
        const int b = std::min(bins - 1, int(std::sqrt(r2) * inv_dr));
        p.dot_sum[b] += dot;
        p.dot2_sum[b] += dot * dot;
        ++p.count[b];
      }
    };
#pragma omp for schedule(static)  // fixed partition: the same sums on every call
    for (int c = 0; c < grid.cell_count(); ++c) {
      const Vec<D> zero{};
      for (std::uint32_t q = grid.begin(c); q < grid.end(c); ++q) visit(q, q + 1, grid.end(c), zero);
      grid.for_each_stencil_cell(c, true, [&](int b, const Vec<D>& shift) {
        for (std::uint32_t q = grid.begin(c); q < grid.end(c); ++q) visit(q, grid.begin(b), grid.end(b), shift);
      });
    }
  }
  PairSums total;
  for (const PairSums& p : part) total.add(p);
  total.u2_sum = 0;
  for (const auto& v : s.field) total.u2_sum += norm2(v);
  total.particles = std::int64_t(n);
  return total;
}

std::vector<double> pair_correlation(const PairSums& p) {
  const double mean_u2 = p.u2_sum / double(p.particles);
  std::vector<double> c(p.count.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t b = 0; b < c.size(); ++b)
    if (p.count[b] > 0) c[b] = p.dot_sum[b] / double(p.count[b]) / mean_u2;
  return c;
}

std::vector<double> pair_correlation_stderr(const PairSums& p) {
  const double mean_u2 = p.u2_sum / double(p.particles);
  std::vector<double> e(p.count.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t b = 0; b < e.size(); ++b) {
    const double n = double(p.count[b]);
    if (n < 2) continue;
    const double mean = p.dot_sum[b] / n, var = std::max(0.0, p.dot2_sum[b] / n - mean * mean);
    e[b] = std::sqrt(var / (n - 1)) / mean_u2;
  }
  return e;
}

std::vector<double> field_correlation(int dimension, const std::vector<double>& k, const std::vector<double>& E,
                                      const std::vector<double>& r) {
  double norm = 0;
  for (double v : E) norm += v;
  std::vector<double> c(r.size(), 0.0);
  for (std::size_t b = 0; b < r.size(); ++b) {
    double sum = 0;
    for (std::size_t m = 0; m < k.size(); ++m) {
      const double x = k[m] * r[b];
      const double j = dimension == 3 ? (x == 0 ? 1.0 : std::sin(x) / x) : std::cyl_bessel_j(0.0, x);
      sum += E[m] * j;
    }
    c[b] = sum / norm;
  }
  return c;
}

TailFit fit_exponential_tail(const std::vector<double>& r, const std::vector<double>& c, double r_min, double r_max) {
  std::vector<double> x, y;
  for (std::size_t b = 0; b < r.size(); ++b) {
    if (r[b] < r_min) continue;
    if (r[b] > r_max || !(c[b] > 0)) break;
    x.push_back(r[b]);
    y.push_back(std::log(c[b]));
  }
  TailFit t;
  t.points = int(x.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (x.size() < 3) {
    t.xi = t.xi_stderr = nan;
    return t;
  }
  const LineFit f = fit_line(x, y);
  t.xi = -1 / f.slope;
  t.xi_stderr = f.slope_stderr / (f.slope * f.slope);
  return t;
}

template PairSums pair_sums<2>(const Snapshot<2>&, double, double);
template PairSums pair_sums<3>(const Snapshot<3>&, double, double);

}  // namespace granflow::analysis
