// What `granflow fssa` writes: the HDF5 output file (layout below), the
// summary JSON and the printed table.
//
//   /fssa                      attrs: format_version, routes, primary_route, dimension,
//                              confidence, bootstrap_replicates, bootstrap_seed,
//                              bins_per_decade, min_bin_count, fit_min_size, steady_strain,
//                              bootstrap_blocks, drop_threshold_absolute, drop_threshold_multiple,
//                              drop_threshold_relative, merge_rise, threshold_scan_multiples, units
//   /fssa/provenance           attrs: code and dependency versions, host, time, command line
//   /fssa/inputs               attrs: run_files, analysis_files (string arrays)
//   /fssa/<route>              attrs: dimension, sizes, runs, events, fit_status, tau,
//                              tau_ci_low, tau_ci_high, d_f, d_f_ci_low, d_f_ci_high,
//                              collapse_quality, collapse_points, bootstrap_successes,
//                              bootstrap_failures, d_f_ccdf(_ci_low, _ci_high), ccdf_distance,
//                              ccdf_bootstrap_successes, predicted_spectrum_exponent(_ci_low,
//                              _ci_high), predicted_spectrum_exponent_ccdf(_ci_low, _ci_high),
//                              drop_threshold, drop_threshold_multiple, largest_noise,
//                              measured_spectrum_exponent(_stderr), measured_spectrum_files
//   /fssa/<route>/runs         file (attr, string array), box_length, events, drop_threshold,
//                              noise, own_threshold, own_threshold_events
//   /fssa/<route>/energy_bin_edges, /fssa/<route>/bootstrap/{tau, d_f, d_f_ccdf}
//   /fssa/<route>/threshold_scan  (MD) multiple, threshold, merge_rise, events, own_events, tau,
//                              d_f, collapse_quality, d_f_ccdf, d_f_ccdf_own
//   /fssa/<route>/L_<k>        attrs: box_length, box_length_code, runs, events, files
//     catalogue/               the events in code units (event_catalogue.hpp) + run
//     ccdf_energy_drop/        energy_drop, probability
//     ccdf_stress_drop/        stress_drop, probability
//     density_energy_drop/     energy_drop, density, error, count
//     collapsed/               (with a fit) x, ccdf, ccdf_scaled, density_x,
//                              density_scaled, density_scaled_error
//     collapsed_seed/          x = Delta E / L^d_f at the seed's d_f (attr), ccdf
// Missing numbers (no fit, no measured exponent) are NaN. Every dataset has
// a `unit` attribute.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "avalanche/fssa.hpp"
#include "avalanche/measured_spectrum.hpp"

namespace granflow::avalanche {

struct FssaReport {
  std::vector<RouteResult> routes;  // "md" first
  std::vector<MeasuredSpectrum> measured;
  FssaOptions options;
  LoadOptions load;
  std::vector<std::filesystem::path> run_files, analysis_files;
  std::vector<std::pair<std::string, std::string>> provenance;
};

// Writes to a temporary file beside `path` and renames it over; refuses an
// existing path unless overwrite.
void write_fssa_file(const std::filesystem::path& path, const FssaReport& report, bool overwrite);

// Keys of study-level results for the primary route at top level, and
// with md_ / aqs_ prefixes when both routes are present. NaN -> null.
nlohmann::json fssa_summary(const FssaReport& report);

// The human-readable table, with the unit of every column.
std::string fssa_table(const FssaReport& report);

}  // namespace granflow::avalanche
