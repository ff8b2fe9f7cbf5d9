#include "analysis/clusters.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "analysis/cell_grid.hpp"

namespace granflow::analysis {

namespace {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// |sum of unit vectors| / count over members [begin, end).
double polar_order_of(const double* vectors, int components, const std::int64_t* begin, const std::int64_t* end) {
  double sum[3] = {0, 0, 0};
  for (const std::int64_t* m = begin; m != end; ++m) {
    const double* v = vectors + *m * components;
    double n2 = 0;
    for (int a = 0; a < components; ++a) n2 += v[a] * v[a];
    if (n2 == 0) continue;  // no direction: adds nothing to the order
    const double inv = 1 / std::sqrt(n2);
    for (int a = 0; a < components; ++a) sum[a] += v[a] * inv;
  }
  double s2 = 0;
  for (int a = 0; a < components; ++a) s2 += sum[a] * sum[a];
  return begin == end ? 0.0 : std::sqrt(s2) / double(end - begin);
}

}  // namespace

template <int D>
std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs(const Snapshot<D>& s) {
  const double r_big = *std::max_element(s.radius.begin(), s.radius.end());
  const CellGrid<D> grid(s.box, s.position, 2 * r_big);
  // Cell by cell with the half stencil (each pair and image once), each
  // stencil cell located once per cell; positions copied in cell order.
  // Lists of fixed blocks of cells, joined in block order: the same list
  // for any thread count.
  const auto& order = grid.order();
  const std::size_t n = s.size();
  std::vector<Vec<D>> x(n);
  std::vector<double> radius(n);
  for (std::size_t q = 0; q < n; ++q) {
    x[q] = s.position[order[q]];
    radius[q] = s.radius[order[q]];
  }
  const int cells = grid.cell_count(), block = 256, blocks = (cells + block - 1) / block;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> part(blocks);
  const auto add = [&](auto& out, std::uint32_t q, std::uint32_t t, const Vec<D>& rs) {
    const double reach = radius[q] + radius[t];
    if (q != t && norm2(rs - x[t]) < reach * reach)  // q == t: an image of itself, no contact
      out.emplace_back(std::min(order[q], order[t]), std::max(order[q], order[t]));
  };
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < blocks; ++k)
    for (int c = k * block; c < std::min(cells, (k + 1) * block); ++c) {
      for (std::uint32_t q = grid.begin(c); q < grid.end(c); ++q)
        for (std::uint32_t t = q + 1; t < grid.end(c); ++t) add(part[k], q, t, x[q]);
      grid.for_each_stencil_cell(c, true, [&](int b, const Vec<D>& shift) {
        for (std::uint32_t q = grid.begin(c); q < grid.end(c); ++q)
          for (std::uint32_t t = grid.begin(b); t < grid.end(b); ++t) add(part[k], q, t, x[q] - shift);
      });
    }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (const auto& p : part) pairs.insert(pairs.end(), p.begin(), p.end());
  return pairs;
}

double polar_order(const std::vector<double>& vectors, int components, const std::vector<std::int64_t>& members) {
  if (components < 1 || components > 3) throw std::invalid_argument("polar_order: 1 to 3 components");
  return polar_order_of(vectors.data(), components, members.data(), members.data() + members.size());
}

template <int D>
Clusters vortex_clusters(const Snapshot<D>& s, const std::vector<double>& omega, double theta_c) {
  constexpr int W = kOmegaComponents<D>;
  const double cos_c = std::cos(theta_c);
  const std::size_t n = s.size();
  UnionFind uf(n);
  for (const auto& [i, j] : contact_pairs(s)) {
    double dot = 0, ni = 0, nj = 0;
    for (int a = 0; a < W; ++a) {
      dot += omega[i * W + a] * omega[j * W + a];
      ni += omega[i * W + a] * omega[i * W + a];
      nj += omega[j * W + a] * omega[j * W + a];
    }
    // angle < theta_c  <=>  cos(angle) > cos(theta_c); zero vectors have no angle.
    if (ni > 0 && nj > 0 && dot > cos_c * std::sqrt(ni * nj)) uf.unite(i, j);
  }
  Clusters c;
  c.label.assign(n, -1);
  std::vector<std::int64_t> label_of_root(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = uf.find(std::uint32_t(i));
    if (label_of_root[r] < 0) {
      label_of_root[r] = std::int64_t(c.size.size());
      c.size.push_back(0);
    }
    c.label[i] = label_of_root[r];
    ++c.size[c.label[i]];
  }
  // Members of each cluster, ascending, in one array (counting sort by label).
  std::vector<std::int64_t> first(c.size.size() + 1, 0), members(n);
  for (std::size_t k = 0; k < c.size.size(); ++k) first[k + 1] = first[k] + c.size[k];
  std::vector<std::int64_t> next(first.begin(), first.end() - 1);
  for (std::size_t i = 0; i < n; ++i) members[next[c.label[i]]++] = std::int64_t(i);
  c.psi.resize(c.size.size());
  for (std::size_t k = 0; k < c.size.size(); ++k)
    c.psi[k] = polar_order_of(omega.data(), W, members.data() + first[k], members.data() + first[k + 1]);
  return c;
}

template std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs<2>(const Snapshot<2>&);
template std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs<3>(const Snapshot<3>&);
template Clusters vortex_clusters<2>(const Snapshot<2>&, const std::vector<double>&, double);
template Clusters vortex_clusters<3>(const Snapshot<3>&, const std::vector<double>&, double);

}  // namespace granflow::analysis
