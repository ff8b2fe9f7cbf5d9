// The coarse-grained vorticity (coarse_grain.hpp, docs/physics.md section 5):
// the pipeline computes it once per snapshot for every accumulator that needs
// it; this part records the kernel and, with the PDFs, omega's spread.
#pragma once
#include <vector>

#include "analysis/accumulator.hpp"

namespace granflow::analysis {

class VorticityAccumulator : public AccumulatorOf<VorticityAccumulator> {
 public:
  explicit VorticityAccumulator(const AnalysisSetup& setup) : setup_(setup) {}

  bool needs_fields() const override { return true; }
  template <int D>
  void add_snapshot(const SnapshotView<D>&) {}
  void merge_from(const VorticityAccumulator&) {}
  void finish(const Accumulators& earlier) override;
  void write(hid_t analysis_group) const override;
  void summarise(nlohmann::json&) const override {}
  std::string timing_name() const override { return "vorticity"; }

 private:
  AnalysisSetup setup_;
  std::vector<double> omega_std_;  // per component, from the PDFs when analysed
};

}  // namespace granflow::analysis
