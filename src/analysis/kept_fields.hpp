// --keep-fields: each snapshot's coarse-grained density, velocity and
// vorticity and its cluster labels, per particle in tag order, stored as
// /analysis/fields/snapshot_NNNNN.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/accumulator.hpp"

namespace granflow::analysis {

struct KeptFields {
  std::vector<double> rho, du, omega;
  std::vector<std::int64_t> label;
};

class KeptFieldsAccumulator : public AccumulatorOf<KeptFieldsAccumulator> {
 public:
  explicit KeptFieldsAccumulator(const AnalysisSetup& setup) : setup_(setup) {}

  bool needs_fields() const override { return true; }
  bool needs_clusters() const override { return true; }
  template <int D>
  void add_snapshot(const SnapshotView<D>& s) {
    KeptFields f;
    f.rho = s.fields->rho;
    for (const auto& v : s.fields->du)
      for (int a = 0; a < D; ++a) f.du.push_back(v[a]);
    f.omega = s.fields->omega;
    f.label = s.clusters->label;
    kept_.push_back(std::move(f));
  }
  void merge_from(const KeptFieldsAccumulator& b) { kept_.insert(kept_.end(), b.kept_.begin(), b.kept_.end()); }
  void finish(const Accumulators&) override {}
  void write(hid_t analysis_group) const override;
  void summarise(nlohmann::json&) const override {}
  std::string timing_name() const override { return ""; }

 private:
  AnalysisSetup setup_;
  std::vector<KeptFields> kept_;
};

}  // namespace granflow::analysis
