// PDFs of each component of du and of the coarse-grained vorticity
// (pdf.hpp): the values pooled over snapshots, and per snapshot their raw
// power sums, which add exactly across runs.
#pragma once
#include <vector>

#include "analysis/accumulator.hpp"
#include "analysis/pdf.hpp"

namespace granflow::analysis {

struct PdfResults {
  std::vector<Pdf> du, omega;  // du: x, y[, z]; omega: x, y, z (3D) or z (2D)
};

class PdfAccumulator : public AccumulatorOf<PdfAccumulator> {
 public:
  explicit PdfAccumulator(const AnalysisSetup& setup);

  bool needs_fields() const override { return true; }
  template <int D>
  void add_snapshot(const SnapshotView<D>& s);
  void merge_from(const PdfAccumulator& other);
  void finish(const Accumulators& earlier) override;
  void write(hid_t analysis_group) const override;
  void summarise(nlohmann::json& summary) const override;
  std::vector<TableRow> table() const override;
  std::string timing_name() const override { return "pdf"; }

  const PdfResults& results() const { return r_; }

 private:
  AnalysisSetup setup_;
  std::vector<std::vector<double>> du_values_, omega_values_;       // per component, pooled
  std::vector<std::vector<PowerSums>> du_moments_, omega_moments_;  // [snapshot][component]
  PdfResults r_;
};

}  // namespace granflow::analysis
