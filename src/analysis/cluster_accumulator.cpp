#include "analysis/cluster_accumulator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>

#include "io/h5.hpp"

namespace granflow::analysis {

ClusterAccumulator::ClusterAccumulator(const AnalysisSetup& setup)
    : setup_(setup), size_count_(setup.particles + 1, 0), psi_sum_(setup.particles + 1, 0.0) {}

void ClusterAccumulator::add_clusters(const Clusters& cl) {
  const double psi_c = std::cos(setup_.options.theta_c);
  std::map<std::int64_t, std::int64_t> sizes;
  for (std::size_t c = 0; c < cl.size.size(); ++c) ++sizes[cl.size[c]];
  snapshot_sizes_.emplace_back(sizes.begin(), sizes.end());
  for (std::size_t c = 0; c < cl.size.size(); ++c) {
    ++size_count_[cl.size[c]];
    psi_sum_[cl.size[c]] += cl.psi[c];
    if (cl.size[c] >= 2) {
      ++clusters_2plus_;
      multiaxial_ += cl.psi[c] < psi_c;
    }
  }
}

void ClusterAccumulator::merge_from(const ClusterAccumulator& b) {
  for (std::size_t c = 0; c < size_count_.size(); ++c) {
    size_count_[c] += b.size_count_[c];
    psi_sum_[c] += b.psi_sum_[c];
  }
  snapshot_sizes_.insert(snapshot_sizes_.end(), b.snapshot_sizes_.begin(), b.snapshot_sizes_.end());
  multiaxial_ += b.multiaxial_;
  clusters_2plus_ += b.clusters_2plus_;
}

void ClusterAccumulator::finish(const Accumulators&) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::int64_t n = setup_.particles;
  r_ = ClusterResults{};
  ClusterResults& r = r_;
  // Log bins on the integers: edges grow by 10^(1/10), at least by one.
  std::vector<std::int64_t> edges{1};
  while (edges.back() <= n)
    edges.push_back(std::max(edges.back() + 1, std::int64_t(std::ceil(edges.back() * 1.2589254))));
  std::int64_t total = 0;
  double size_sum = 0;
  for (std::int64_t s = 1; s <= n; ++s) {
    total += size_count_[s];
    size_sum += double(s) * double(size_count_[s]);
  }
  r.cluster_count = total;
  r.mean_cluster_size = total ? size_sum / double(total) : kNaN;
  for (std::size_t j = 0; j + 1 < edges.size(); ++j) {
    std::int64_t c = 0;
    double psi = 0;
    for (std::int64_t s = edges[j]; s < edges[j + 1] && s <= n; ++s) {
      c += size_count_[s];
      psi += psi_sum_[s];
    }
    r.size_edges.push_back(double(edges[j]));
    r.size_centre.push_back(std::sqrt(double(edges[j]) * double(edges[j + 1] - 1)));
    r.size_pdf.push_back(total ? double(c) / (double(total) * double(edges[j + 1] - edges[j])) : kNaN);
    r.psi_of_size.push_back(c ? psi / double(c) : kNaN);
  }
  r.size_edges.push_back(double(edges.back()));
  r.clusters = fit_cluster_sizes(size_count_, n, setup_.options.cluster_min_size, snapshot_sizes_,
                                 setup_.options.cluster_bootstrap);
  r.xi_c = std::pow(r.clusters.fit.nu, 1.0 / setup_.dimension);
  r.multiaxial_fraction = clusters_2plus_ ? double(multiaxial_) / double(clusters_2plus_) : kNaN;
}

void ClusterAccumulator::write(hid_t root) const {
  const ClusterResults& r = r_;
  const AnalysisOptions& o = setup_.options;
  const io::h5::Group g = io::h5::create_group(root, "clusters", true);
  write_vector(g, "size_edges", r.size_edges);
  write_vector(g, "N_C", r.size_centre);
  write_vector(g, "P", r.size_pdf);
  write_vector(g, "psi", r.psi_of_size);
  io::h5::write_dataset<std::int64_t>(g, "size_count", {size_count_.size()}, size_count_);
  write_vector(g, "psi_sum", psi_sum_);
  const auto& f = r.clusters.fit;
  io::h5::write_attribute(g, "alpha", f.alpha);
  io::h5::write_attribute(g, "alpha_stderr", f.alpha_stderr);
  io::h5::write_attribute(g, "nu", f.nu);
  io::h5::write_attribute(g, "nu_stderr", f.nu_stderr);
  io::h5::write_attribute(g, "fit_converged", int(f.converged));
  io::h5::write_attribute(g, "fit_min_size", r.clusters.n_min);
  io::h5::write_attribute(
      g, "fit_min_size_method",
      std::string(r.clusters.n_min_chosen ? "Kolmogorov-Smirnov distance (Clauset, Shalizi and Newman 2009)"
                                          : "given (--cluster-min-size)"));
  io::h5::write_attribute(g, "ks_distance", r.clusters.ks_distance);
  io::h5::write_attribute(g, "alpha_bootstrap_stderr", r.clusters.alpha_bootstrap_stderr);
  io::h5::write_attribute(g, "nu_bootstrap_stderr", r.clusters.nu_bootstrap_stderr);
  io::h5::write_attribute(g, "bootstrap_replicates", r.clusters.bootstrap_replicates);
  io::h5::write_attribute(g, "xi_c", r.xi_c);
  io::h5::write_attribute(g, "theta_c", o.theta_c);
  io::h5::write_attribute(g, "psi_c", std::cos(o.theta_c));
  io::h5::write_attribute(g, "multiaxial_fraction", r.multiaxial_fraction);
  io::h5::write_attribute(g, "multiaxial_definition",
                          std::string("fraction of clusters with N_C >= 2 and psi < psi_c"));
  io::h5::write_attribute(g, "multiaxial_count", multiaxial_);
  io::h5::write_attribute(g, "clusters_2plus", clusters_2plus_);
  io::h5::write_attribute(g, "clusters", r.cluster_count);
  io::h5::write_attribute(g, "mean_size", r.mean_cluster_size);
}

void ClusterAccumulator::summarise(nlohmann::json& j) const {
  const ClusterResults& r = r_;
  j["cluster_alpha"] = json_number(r.clusters.fit.alpha);
  j["cluster_nu"] = json_number(r.clusters.fit.nu);
  j["cluster_alpha_stderr"] = json_number(r.clusters.alpha_bootstrap_stderr);
  j["cluster_nu_stderr"] = json_number(r.clusters.nu_bootstrap_stderr);
  j["cluster_fit_min_size"] = r.clusters.n_min;
  j["cluster_ks_distance"] = json_number(r.clusters.ks_distance);
  j["xi_c"] = json_number(r.xi_c);
  j["multiaxial_fraction"] = json_number(r.multiaxial_fraction);
}

std::vector<TableRow> ClusterAccumulator::table() const {
  const ClusterResults& r = r_;
  const double none = std::nan("");
  return {{fmt::format("cluster alpha (N_C >= {})", r.clusters.n_min), r.clusters.fit.alpha,
           r.clusters.alpha_bootstrap_stderr},
          {"cluster nu", r.clusters.fit.nu, r.clusters.nu_bootstrap_stderr},
          {"xi_C = nu^(1/d)", r.xi_c, none},
          {"multiaxial fraction", r.multiaxial_fraction, none}};
}

}  // namespace granflow::analysis
