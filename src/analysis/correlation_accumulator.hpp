// Correlations of the nonaffine field (docs/physics.md section 5): the
// seed's density-weighted C(r) with its weighted exponential fit for xi_S,
// C_pair, and C_field from the spectrum's pooled e(k) when the spectrum is
// analysed too (it comes before this in the list).
#pragma once
#include <vector>

#include "analysis/accumulator.hpp"
#include "analysis/correlation.hpp"

namespace granflow::analysis {

struct CorrelationResults {
  std::vector<double> r, c, c_stderr, c_pair, c_pair_stderr, c_field;  // c_field empty without the spectrum
  TailFit xi, xi_pair, xi_field;
};

class CorrelationAccumulator : public AccumulatorOf<CorrelationAccumulator> {
 public:
  explicit CorrelationAccumulator(const AnalysisSetup& setup) : setup_(setup) {}

  template <int D>
  void add_snapshot(const SnapshotView<D>& s) {
    rows_.push_back(pair_sums(s.snapshot, setup_.r_max, setup_.options.dr));
  }
  void merge_from(const CorrelationAccumulator& other);
  void finish(const Accumulators& earlier) override;
  void write(hid_t analysis_group) const override;
  void summarise(nlohmann::json& summary) const override;
  std::vector<TableRow> table() const override;
  std::string timing_name() const override { return "correlation"; }

  const CorrelationResults& results() const { return r_; }

 private:
  AnalysisSetup setup_;
  std::vector<PairSums> rows_;
  CorrelationResults r_;
};

}  // namespace granflow::analysis
