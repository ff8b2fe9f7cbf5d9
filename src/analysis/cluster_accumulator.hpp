// Vortex clusters (clusters.hpp, docs/physics.md section 5): the count of
// clusters of each size and their summed polar order, pooled over
// snapshots (each snapshot's sizes kept for the bootstrap); P(N_C) in log
// bins, psi(N_C), the cut-off power-law fit with its KS cut, xi_C and the
// multiaxial fraction.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/accumulator.hpp"
#include "analysis/cluster_fit.hpp"

namespace granflow::analysis {

struct ClusterResults {
  std::vector<double> size_edges, size_centre, size_pdf, psi_of_size;
  ClusterFit clusters;
  double xi_c = 0, multiaxial_fraction = 0, mean_cluster_size = 0;
  std::int64_t cluster_count = 0;
};

class ClusterAccumulator : public AccumulatorOf<ClusterAccumulator> {
 public:
  explicit ClusterAccumulator(const AnalysisSetup& setup);

  bool needs_fields() const override { return true; }
  bool needs_clusters() const override { return true; }
  template <int D>
  void add_snapshot(const SnapshotView<D>& s) {
    add_clusters(*s.clusters);
  }
  void merge_from(const ClusterAccumulator& other);
  void finish(const Accumulators& earlier) override;
  void write(hid_t analysis_group) const override;
  void summarise(nlohmann::json& summary) const override;
  std::vector<TableRow> table() const override;
  std::string timing_name() const override { return "clusters"; }

  const ClusterResults& results() const { return r_; }

 private:
  void add_clusters(const Clusters& cl);

  AnalysisSetup setup_;
  std::vector<std::int64_t> size_count_;              // clusters of each size 0..N
  std::vector<double> psi_sum_;                       // sum of psi over the clusters of each size
  std::vector<SizeCounts> snapshot_sizes_;            // per snapshot, for the bootstrap
  std::int64_t multiaxial_ = 0, clusters_2plus_ = 0;  // clusters with N_C >= 2 and psi < psi_c / with N_C >= 2
  ClusterResults r_;
};

}  // namespace granflow::analysis
