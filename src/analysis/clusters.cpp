#include "analysis/clusters.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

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

}  // namespace

template <int D>
std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs(const Snapshot<D>& s) {
  const double r_big = *std::max_element(s.radius.begin(), s.radius.end());
  const CellGrid<D> grid(s.box, s.position, 2 * r_big);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::size_t i = 0; i < s.size(); ++i)
    grid.for_each_neighbour(s.position, i, [&](std::uint32_t j, const Vec<D>& dr) {
      const double reach = s.radius[i] + s.radius[j];
      if (j > i && norm2(dr) < reach * reach) pairs.emplace_back(std::uint32_t(i), j);
    });
  return pairs;
}

double polar_order(const std::vector<double>& vectors, int components, const std::vector<std::int64_t>& members) {
  std::vector<double> sum(components, 0.0);
  for (std::int64_t i : members) {
    double n2 = 0;
    for (int a = 0; a < components; ++a) n2 += vectors[i * components + a] * vectors[i * components + a];
    if (n2 == 0) continue;  // no direction: adds nothing to the order
    const double inv = 1 / std::sqrt(n2);
    for (int a = 0; a < components; ++a) sum[a] += vectors[i * components + a] * inv;
  }
  double s2 = 0;
  for (double v : sum) s2 += v * v;
  return members.empty() ? 0.0 : std::sqrt(s2) / double(members.size());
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
  std::vector<std::vector<std::int64_t>> members;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = uf.find(std::uint32_t(i));
    if (label_of_root[r] < 0) {
      label_of_root[r] = std::int64_t(members.size());
      members.emplace_back();
    }
    c.label[i] = label_of_root[r];
    members[c.label[i]].push_back(std::int64_t(i));
  }
  for (const auto& m : members) {
    c.size.push_back(std::int64_t(m.size()));
    c.psi.push_back(polar_order(omega, W, m));
  }
  return c;
}

template std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs<2>(const Snapshot<2>&);
template std::vector<std::pair<std::uint32_t, std::uint32_t>> contact_pairs<3>(const Snapshot<3>&);
template Clusters vortex_clusters<2>(const Snapshot<2>&, const std::vector<double>&, double);
template Clusters vortex_clusters<3>(const Snapshot<3>&, const std::vector<double>&, double);

}  // namespace granflow::analysis
