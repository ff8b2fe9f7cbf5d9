// Options of `granflow analyze`, lengths in code units (2 R_S = 1), and
// their registry: each numeric option's flag, summary key, help, check and
// how its default follows the mean diameter, declared once. The command
// line, the stored options JSON and the checks all read the registry.
#pragma once
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/part.hpp"

namespace granflow::analysis {

constexpr double kMeanDiameter = 1.2;  // d_m = R_S + R_L in code units at the default size ratio

struct AnalysisOptions {
  static constexpr double kDefault = std::numeric_limits<double>::quiet_NaN();  // "from the box"

  double from_strain = -std::numeric_limits<double>::infinity();
  double to_strain = std::numeric_limits<double>::infinity();
  Parts parts = all_parts();
  bool keep_fields = false;
  // spectrum
  double k_max = 2 * M_PI / kMeanDiameter;  // largest shell centre
  double fit_k_min = kDefault;              // default 2 pi / L
  double fit_k_max = 2 * M_PI / (3 * kMeanDiameter);
  double nufft_tolerance = 1e-8;  // worst wavevector within ~1.5e-7 of the direct sum (test_nufft_margin)
  bool direct_spectrum = false;   // the reference sum instead of the NUFFT
  // correlation
  double r_max = kDefault;  // default L / 2
  double dr = 0.05;
  double xi_r_min = 2 * kMeanDiameter;
  double xi_r_max = kDefault;  // default r_max
  // coarse-grained fields and clusters
  double cg_width = kMeanDiameter;
  double cg_cut = 3 * kMeanDiameter;
  double theta_c = M_PI / 6;
  int pdf_bins = 101;
  int cluster_min_size = 0;    // smallest size in the likelihood fit; 0: by the KS distance
  int cluster_bootstrap = 50;  // bootstrap replicates over snapshots for the fit's errors

  bool wants(Part part) const { return parts.count(part) > 0; }
};

// How a default follows the run's mean diameter (with_mean_diameter).
enum class Scaling { none, length, wavenumber };

struct NumericOption {
  const char* flag;  // command-line flag, also the name in error messages
  const char* key;   // key of the stored options JSON
  const char* help;
  std::variant<double AnalysisOptions::*, int AnalysisOptions::*> member;
  bool show_default;  // a default that does not depend on the box
  Scaling scaling;
  bool (*valid)(double);    // nullptr: any value
  const char* requirement;  // what `valid` asks, for the message: "{flag} must be {requirement}"

  double value(const AnalysisOptions& o) const;
};

// Every numeric option of analyze that has a flag, in --help order.
const std::vector<NumericOption>& numeric_options();

// Throws UsageError naming the flag for an option that fails its check.
void check_options(const AnalysisOptions& o);

// The length options not given on the command line (`given` holds their
// flag names) rescaled from d_m = kMeanDiameter to the run's own d_m, so
// every default stays the same multiple of the mean diameter.
AnalysisOptions with_mean_diameter(AnalysisOptions o, double d_m, const std::set<std::string>& given);

// The options as stored in an analysis file's provenance; r_max resolved.
nlohmann::json options_json(const AnalysisOptions& o, double r_max);

}  // namespace granflow::analysis
