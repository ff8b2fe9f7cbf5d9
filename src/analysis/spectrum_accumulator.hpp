// E(k) of the nonaffine field: per snapshot the shell sums of the mode
// power (spectrum.hpp), pooled at the end; the exponent by the shell-averaged
// power law with a block jackknife, and beside it the fits at shell mean |k|
// and at shell centres (spectrum_fit.hpp, docs/physics.md section 5).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/accumulator.hpp"
#include "analysis/spectrum.hpp"

namespace granflow::analysis {

struct SpectrumResults {
  // per shell its centre k, mean |k|, wavevector count (pooled), e and E at the centre
  std::vector<double> k, k_mean, e, E;
  std::vector<std::int64_t> k_count;
  // beta: the primary (shell-averaged power law); beside it, named, the
  // straight lines at each shell's mean |k| and at shell centres
  double beta = 0, beta_stderr = 0, fit_k_min = 0, fit_k_max = 0;
  double beta_mean_k = 0, beta_mean_k_stderr = 0, beta_centre = 0, beta_centre_stderr = 0;
  int fit_shells = 0;
  std::string beta_stderr_method;
  // the primary exponent over other windows inside the fit range, and local
  // slopes (over shells m - 1, m, m + 1, placed at the centre shell's k)
  std::vector<double> window_k_min, window_k_max, window_beta, window_beta_stderr;
  std::vector<std::int64_t> window_shells;
  std::vector<double> local_k, local_slope;
};

class SpectrumAccumulator : public AccumulatorOf<SpectrumAccumulator> {
 public:
  // Throws UsageError when the fit range holds fewer than 3 shells.
  explicit SpectrumAccumulator(const AnalysisSetup& setup);

  template <int D>
  void add_snapshot(const SnapshotView<D>& s);
  void merge_from(const SpectrumAccumulator& other);
  void finish(const Accumulators& earlier) override;
  void write(hid_t analysis_group) const override;
  void summarise(nlohmann::json& summary) const override;
  std::vector<TableRow> table() const override;
  std::string timing_name() const override { return "spectrum"; }

  const SpectrumResults& results() const { return r_; }
  std::size_t snapshots() const { return rows_.size(); }

 private:
  AnalysisSetup setup_;
  std::vector<int> fit_;  // shell indices in the fit range
  std::vector<ShellSums> rows_;
  SpectrumResults r_;
};

}  // namespace granflow::analysis
