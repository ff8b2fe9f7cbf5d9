// The measured E(k) exponent that `granflow analyze` writes: attributes
// `exponent` and `exponent_stderr` of /analysis/spectrum in its output file.
// The route of an analysis file is the common driver of its inputs
// (provenance `input_modes`): "md", "aqs", "mixed" when they differ (then
// it applies to no route), or unknown when not recorded (then it is
// compared with every route).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace granflow::avalanche {

struct MeasuredSpectrum {
  std::filesystem::path path;
  std::string route;  // "md", "aqs", "mixed" or "" (unknown)
  double exponent = 0;
  double stderr_ = 0;        // NaN when the file has none
  double box_length = 0;     // code units; exponents of different sizes are never pooled
  double mean_diameter = 0;  // d_m of the analysed runs in code lengths; 0 when not recorded
};

// Throws IoError naming the file when /analysis/spectrum or `exponent` is missing.
MeasuredSpectrum read_measured_spectrum(const std::filesystem::path& path);

// Throws UsageError naming both files when an analysis file's recorded d_m
// differs from the runs' `mean_diameter` (`run_file`): one report, one unit.
void check_mean_diameter(const std::vector<MeasuredSpectrum>& files, double mean_diameter,
                         const std::filesystem::path& run_file);

struct CombinedExponent {
  double value, stderr_;  // NaN when no file applies
  std::size_t files = 0;
  double box_length = 0;  // the size it is measured at
};

// The exponent at the largest box among the files of `route` (and of
// unknown route), the headline: never pooled across sizes, which the
// spectrum's finite-size trend would bias. Files of that one size pool
// by their inverse-variance mean; a plain mean with the standard error of
// the spread when any file lacks an error.
CombinedExponent combine_measured(const std::vector<MeasuredSpectrum>& files, const std::string& route);

// The same at every box length of the route, smallest first: the size trend.
std::vector<CombinedExponent> measured_by_size(const std::vector<MeasuredSpectrum>& files, const std::string& route);

}  // namespace granflow::avalanche
