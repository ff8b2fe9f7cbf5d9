// Options of `granflow analyze`; lengths in code units (2 R_S = 1).
#pragma once
#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace granflow::analysis {

constexpr double kMeanDiameter = 1.2;  // d_m = R_S + R_L in code units

// The parts of the pipeline, in the order they run.
inline const std::set<std::string>& all_parts() {
  static const std::set<std::string> parts{"pdf", "spectrum", "correlation", "vorticity", "clusters"};
  return parts;
}

struct AnalysisOptions {
  static constexpr double kDefault = std::numeric_limits<double>::quiet_NaN();  // "from the box"

  double from_strain = -std::numeric_limits<double>::infinity();
  double to_strain = std::numeric_limits<double>::infinity();
  std::set<std::string> parts = all_parts();
  bool keep_fields = false;
  // spectrum
  double k_max = 2 * M_PI / kMeanDiameter;      // largest shell centre
  double fit_k_min = kDefault;                  // default 2 pi / L
  double fit_k_max = 2 * M_PI / (3 * kMeanDiameter);
  double nufft_tolerance = 1e-8;                // worst wavevector within ~1.5e-7 of the direct sum (test_nufft_margin)
  bool direct_spectrum = false;                 // the reference sum instead of the NUFFT
  // correlation
  double r_max = kDefault;                      // default L / 2
  double dr = 0.05;
  double xi_r_min = 2 * kMeanDiameter;
  double xi_r_max = kDefault;                   // default r_max
  // coarse-grained fields and clusters
  double cg_width = kMeanDiameter;
  double cg_cut = 3 * kMeanDiameter;
  double theta_c = M_PI / 6;
  int pdf_bins = 101;
  int cluster_min_size = 0;                     // smallest size in the likelihood fit; 0: by the KS distance
  int cluster_bootstrap = 50;                   // bootstrap replicates over snapshots for the fit's errors

  bool wants(const std::string& part) const { return parts.count(part) > 0; }
};

// The length options not given on the command line (`given` holds their
// flag names) rescaled from d_m = kMeanDiameter to the run's own d_m, so
// every default stays the same multiple of the mean diameter.
inline AnalysisOptions with_mean_diameter(AnalysisOptions o, double d_m, const std::set<std::string>& given) {
  const double scale = d_m / kMeanDiameter;
  const auto rescale = [&](const char* flag, double& value, bool is_wavenumber) {
    if (!given.count(flag)) value = is_wavenumber ? value / scale : value * scale;
  };
  rescale("--k-max", o.k_max, true);
  rescale("--fit-k-max", o.fit_k_max, true);
  rescale("--xi-r-min", o.xi_r_min, false);
  rescale("--cg-cut", o.cg_cut, false);
  o.cg_width *= scale;  // the kernel's width is d_m itself, never an option
  return o;
}

}  // namespace granflow::analysis
