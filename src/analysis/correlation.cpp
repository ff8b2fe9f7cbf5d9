#include "analysis/correlation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "analysis/cell_grid.hpp"
#include "analysis/pair_histogram.hpp"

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
  const int cells = grid.cell_count();
  // Positions and fields in cell order as flat arrays, each cell padded to
  // whole lanes with far-away points (never within reach, zero field).
  std::vector<std::uint32_t> first(cells + 1, 0);
  for (int c = 0; c < cells; ++c)
    first[c + 1] = first[c] + (grid.end(c) - grid.begin(c) + kLanes - 1) / kLanes * kLanes;
  const std::size_t padded = first[cells];
  std::array<std::vector<double>, D> x, u;
  for (int a = 0; a < D; ++a) {
    x[a].assign(padded, 1e30);
    u[a].assign(padded, 0.0);
  }
  // Within a cell, grouped by octant (2^D sub-cells): a lane block is then
  // compact in space, so more blocks lie wholly out of reach and are skipped.
  std::vector<std::uint32_t> within;
  for (int c = 0; c < cells; ++c) {
    within.assign(grid.order().begin() + grid.begin(c), grid.order().begin() + grid.end(c));
    const auto octant = [&](std::uint32_t i) {
      const Vec<D> f = s.box.fractional(s.position[i]);
      int k = 0;
      for (int m = 0; m < D; ++m) k |= (int(std::floor(f[m] * 2 * grid.cells_per_axis()[m])) & 1) << m;
      return k;
    };
    std::stable_sort(within.begin(), within.end(),
                     [&](std::uint32_t i, std::uint32_t j) { return octant(i) < octant(j); });
    for (std::size_t k = 0; k < within.size(); ++k)
      for (int a = 0; a < D; ++a) {
        x[a][first[c] + k] = s.position[within[k]][a];
        u[a][first[c] + k] = s.field[within[k]][a];
      }
  }
  const double* xp[D];
  const double* up[D];
  for (int a = 0; a < D; ++a) {
    xp[a] = x[a].data();
    up[a] = u[a].data();
  }
  // A fixed partition of the cells into chunks, each with its own
  // histogram, summed in chunk order: the same bits for any thread count.
  const int chunks = std::min(cells, 64);
  std::vector<PairHistogram<D>> part(chunks, PairHistogram<D>(bins, r_max, dr));
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < chunks; ++k) {
    PairHistogram<D>& h = part[k];
    h.clear();
    for (int c = int(std::int64_t(cells) * k / chunks); c < int(std::int64_t(cells) * (k + 1) / chunks); ++c) {
      const auto pairs_with = [&](int b, const Vec<D>& shift, bool same_cell) {
        for (std::uint32_t q = first[c]; q < first[c] + (grid.end(c) - grid.begin(c)); ++q) {
          double ri[D], ui[D];
          for (int a = 0; a < D; ++a) {
            ri[a] = x[a][q] - shift[a];
            ui[a] = u[a][q];
          }
          h.add(ri, ui, xp, up, first[b], first[b + 1], same_cell ? std::int64_t(q) : -1);
        }
      };
      pairs_with(c, Vec<D>{}, true);  // j > i inside the cell
      grid.for_each_stencil_cell(c, true, [&](int b, const Vec<D>& shift) { pairs_with(b, shift, false); });
    }
  }
  PairSums total;
  total.dot_sum.assign(bins, 0.0);
  total.dot2_sum.assign(bins, 0.0);
  total.count.assign(bins, 0);
  for (const PairHistogram<D>& h : part)
    for (int b = 0; b < bins; ++b) {
      const PairBin hb = h[b];
      total.dot_sum[b] += hb.dot;
      total.dot2_sum[b] += hb.dot2;
      total.count[b] += std::int64_t(hb.count);
    }
  total.u2_sum = 0;
  for (const auto& v : s.field) total.u2_sum += norm2(v);
  total.particles = std::int64_t(s.size());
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

namespace {

double shell_volume(int dimension, double r0, double r1) {
  return dimension == 3 ? 4 * M_PI / 3 * (r1 * r1 * r1 - r0 * r0 * r0) : M_PI * (r1 * r1 - r0 * r0);
}

}  // namespace

std::vector<double> density_weighted_correlation(const PairSums& p, int dimension, double rho, double dr) {
  // Pairs are counted once: the ordered sum over i != j is twice dot_sum.
  std::vector<double> c(p.count.size());
  for (std::size_t b = 0; b < c.size(); ++b)
    c[b] = 2 * p.dot_sum[b] / (rho * shell_volume(dimension, b * dr, (b + 1) * dr) * p.u2_sum);
  return c;
}

std::vector<double> density_weighted_correlation_stderr(const PairSums& p, int dimension, double rho, double dr) {
  std::vector<double> e(p.count.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t b = 0; b < e.size(); ++b) {
    const double n = double(p.count[b]);
    if (n < 2) continue;
    const double mean = p.dot_sum[b] / n, var = std::max(0.0, p.dot2_sum[b] / n - mean * mean);
    e[b] = 2 * std::sqrt(n * var * n / (n - 1)) / (rho * shell_volume(dimension, b * dr, (b + 1) * dr) * p.u2_sum);
  }
  return e;
}

std::vector<double> field_correlation(int dimension, const ShellPower& s, const std::vector<double>& r) {
  const double self = s.particles * s.mean_u2;
  const double norm = s.volume * s.particles * (s.particles / s.volume) * s.mean_u2;
  std::vector<double> c(r.size(), 0.0);
  for (std::size_t b = 0; b < r.size(); ++b) {
    double sum = 0;
    for (std::size_t m = 0; m < s.k.size(); ++m) {
      const double x = s.k[m] * r[b];
      const double j = dimension == 3 ? (x == 0 ? 1.0 : std::sin(x) / x) : std::cyl_bessel_j(0.0, x);
      sum += s.modes[m] * (s.mode_power[m] - self) * j;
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
    t.r_min = t.r_max = nan;
    return t;
  }
  const LineFit f = fit_line(x, y);
  t.xi = -1 / f.slope;
  t.xi_stderr = f.slope_stderr / (f.slope * f.slope);
  t.r_min = x.front();
  t.r_max = x.back();
  return t;
}

TailFit fit_weighted_exponential_tail(const std::vector<double>& r, const std::vector<double>& c,
                                      const std::vector<double>& c_stderr, double r_min, double r_max) {
  // Weighted least squares of log C = a + s r, weights w = (C / dC)^2.
  double sw = 0, swx = 0, swy = 0, swxx = 0, swxy = 0;
  TailFit t;
  for (std::size_t b = 0; b < r.size(); ++b) {
    if (r[b] < r_min) continue;
    if (r[b] > r_max || !(c_stderr[b] > 0) || !(c[b] > 2 * c_stderr[b])) break;
    const double w = (c[b] / c_stderr[b]) * (c[b] / c_stderr[b]), y = std::log(c[b]);
    sw += w, swx += w * r[b], swy += w * y, swxx += w * r[b] * r[b], swxy += w * r[b] * y;
    if (t.points++ == 0) t.r_min = r[b];
    t.r_max = r[b];
  }
  const double det = sw * swxx - swx * swx;
  if (t.points < 3 || !(det > 0)) {
    t.xi = t.xi_stderr = t.r_min = t.r_max = std::numeric_limits<double>::quiet_NaN();
    return t;
  }
  const double slope = (sw * swxy - swx * swy) / det;
  t.xi = -1 / slope;
  t.xi_stderr = std::sqrt(sw / det) / (slope * slope);  // from the weights: dC are the bins' errors
  return t;
}

template PairSums pair_sums<2>(const Snapshot<2>&, double, double);
template PairSums pair_sums<3>(const Snapshot<3>&, double, double);

}  // namespace granflow::analysis
