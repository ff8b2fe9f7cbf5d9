// The analysis of many snapshots: per-snapshot raw sums (accumulators) kept
// apart from the results, so snapshots of several runs pool exactly, and the
// results (spectra, correlations, PDFs, clusters, fits) computed from the
// pooled sums at the end.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/cluster_fit.hpp"
#include "analysis/clusters.hpp"
#include "analysis/correlation.hpp"
#include "analysis/fits.hpp"
#include "analysis/options.hpp"
#include "analysis/pdf.hpp"
#include "analysis/spectrum.hpp"

namespace granflow::analysis {

struct SnapshotRecord {
  int input = 0;  // index of the input file
  std::int64_t frame = 0, step = 0;
  double strain = 0, offset = 0;
};

// Per-particle fields of one snapshot, kept for --keep-fields (tag order).
struct KeptFields {
  std::vector<double> rho, du, omega;
  std::vector<std::int64_t> label;
};

struct Timings {
  double spectrum = 0, correlation = 0, vorticity = 0, clusters = 0, pdf = 0;
};

struct Results {
  // spectrum: per shell its centre k, mean |k|, wavevector count (pooled), e and E at the centre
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
  // correlation
  // correlation: the seed's density-weighted C(r) (xi from its weighted fit), C_pair, C_field
  std::vector<double> r, c, c_stderr, c_pair, c_pair_stderr, c_field;
  TailFit xi, xi_pair, xi_field;
  // pdfs (x, y[, z] of du; x, y, z or z of omega)
  std::vector<Pdf> du_pdf, omega_pdf;
  // clusters
  std::vector<double> size_edges, size_centre, size_pdf, psi_of_size;
  CutoffPowerLawFit cluster_fit;  // = clusters.fit
  ClusterFit clusters;
  double xi_c = 0, multiaxial_fraction = 0, mean_cluster_size = 0;
  std::int64_t cluster_count = 0;
};

class Analysis {
 public:
  Analysis(const AnalysisOptions& options, int dimension, double box_length, std::int64_t particles,
           double mean_diameter = kMeanDiameter);

  // Adds one snapshot (d must be the dimension given above).
  template <int D>
  void add(const Snapshot<D>& s, const SnapshotRecord& record);

  // Pools another analysis of the same box and options (snapshots appended).
  void merge(const Analysis& other);

  Results results() const;

  const AnalysisOptions& options() const { return options_; }
  int dimension() const { return d_; }
  double box_length() const { return L_; }
  std::int64_t particles() const { return n_; }
  double mean_diameter() const { return d_m_; }
  int shells() const { return shells_; }
  double r_max() const { return r_max_; }
  const std::vector<SnapshotRecord>& records() const { return records_; }
  const std::vector<ShellSums>& shell_rows() const { return shell_rows_; }
  const std::vector<PairSums>& pair_rows() const { return pair_rows_; }
  const std::vector<std::vector<PowerSums>>& du_moment_rows() const { return du_moments_; }
  const std::vector<std::vector<PowerSums>>& omega_moment_rows() const { return omega_moments_; }
  const std::vector<std::int64_t>& cluster_size_count() const { return size_count_; }
  const std::vector<double>& cluster_psi_sum() const { return psi_sum_; }
  std::int64_t multiaxial_count() const { return multiaxial_; }
  std::int64_t clusters_2plus() const { return clusters_2plus_; }
  const std::vector<KeptFields>& kept_fields() const { return kept_; }
  const Timings& timings() const { return timings_; }

  // Shells whose centre lies in the fit range (the range must hold >= 3).
  std::vector<int> fit_shells() const;
  double fit_k_min() const;

 private:
  void spectrum_results(Results& r) const;

  AnalysisOptions options_;
  int d_;
  double L_;
  std::int64_t n_;
  double d_m_;
  int shells_;
  double r_max_;
  std::vector<SnapshotRecord> records_;
  std::vector<ShellSums> shell_rows_;
  std::vector<PairSums> pair_rows_;
  std::vector<std::vector<double>> du_values_, omega_values_;     // per component, pooled
  std::vector<std::vector<PowerSums>> du_moments_, omega_moments_;  // [snapshot][component]
  std::vector<std::int64_t> size_count_;  // clusters of each size 0..N
  std::vector<SizeCounts> snapshot_sizes_;  // per snapshot, for the bootstrap
  std::vector<double> psi_sum_;           // sum of psi over the clusters of each size
  std::int64_t multiaxial_ = 0, clusters_2plus_ = 0;  // clusters with psi < psi_c / with N_C >= 2
  std::vector<KeptFields> kept_;
  Timings timings_;
};

}  // namespace granflow::analysis
