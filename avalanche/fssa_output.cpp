#include "avalanche/fssa_output.hpp"

#include <cmath>
#include <limits>
#include <system_error>

#include <fmt/format.h>

#include "avalanche/drop_thresholds.hpp"
#include "avalanche/units.hpp"
#include "io/atomic_write.hpp"
#include "io/format_version.hpp"
#include "io/h5.hpp"

namespace granflow::avalanche {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

void column(hid_t loc, const std::string& name, const std::vector<double>& v, const std::string& unit,
            const std::string& description) {
  io::h5::write_dataset(loc, name, {v.size()}, v);
  const io::h5::Dataset d = io::h5::open_dataset(loc, name);
  io::h5::write_attribute(d, "unit", unit);
  io::h5::write_attribute(d, "description", description);
}

void int_column(hid_t loc, const std::string& name, const std::vector<std::int64_t>& v, const std::string& unit,
                const std::string& description) {
  io::h5::write_dataset(loc, name, {v.size()}, v);
  const io::h5::Dataset d = io::h5::open_dataset(loc, name);
  io::h5::write_attribute(d, "unit", unit);
  io::h5::write_attribute(d, "description", description);
}

void strings(hid_t loc, const std::string& name, const std::vector<std::string>& v) {
  // HDF5 cannot store an empty fixed-length string array; "" marks none.
  io::h5::write_attribute(loc, name, v.empty() ? std::vector<std::string>{""} : v);
}

std::vector<std::string> names(const std::vector<std::filesystem::path>& paths) {
  std::vector<std::string> out;
  for (const auto& p : paths) out.push_back(p.string());
  return out;
}

struct FitNumbers {
  double tau = kNaN, tau_lo = kNaN, tau_hi = kNaN, d_f = kNaN, d_f_lo = kNaN, d_f_hi = kNaN, quality = kNaN;
  double d_f_ccdf = kNaN, d_f_ccdf_lo = kNaN, d_f_ccdf_hi = kNaN, ccdf_distance = kNaN;
};
FitNumbers fit_numbers(const RouteResult& r) {
  FitNumbers n;
  if (r.ccdf_fit) {
    n.d_f_ccdf = r.ccdf_fit->best.d_f;
    n.ccdf_distance = r.ccdf_fit->best.distance;
    n.d_f_ccdf_lo = r.ccdf_fit->bootstrap.d_f_low;
    n.d_f_ccdf_hi = r.ccdf_fit->bootstrap.d_f_high;
  }
  if (!r.fit) return n;
  n.tau = r.fit->best.tau;
  n.d_f = r.fit->best.d_f;
  n.quality = r.fit->best.quality;
  n.tau_lo = r.fit->bootstrap.tau_low;
  n.tau_hi = r.fit->bootstrap.tau_high;
  n.d_f_lo = r.fit->bootstrap.d_f_low;
  n.d_f_hi = r.fit->bootstrap.d_f_high;
  return n;
}

std::size_t event_count(const RouteResult& r) {
  std::size_t n = 0;
  for (const auto& g : r.sizes) n += g.events.size();
  return n;
}

void write_collapsed(hid_t group, const SizeGroup& g, const FitNumbers& f) {
  const io::h5::Group c = io::h5::create_group(group, "collapsed");
  io::h5::write_attribute(c, "tau", f.tau);
  io::h5::write_attribute(c, "d_f", f.d_f);
  const double scale = std::pow(g.box_length_dm, f.d_f);
  const std::string x_unit = fmt::format("{} / d_m^d_f", energy_unit());
  std::vector<double> x, scaled;
  for (std::size_t i = 0; i < g.energy.value.size(); ++i) {
    x.push_back(g.energy.value[i] / scale);
    scaled.push_back(g.energy.probability[i] * std::pow(g.box_length_dm, f.d_f * (f.tau - 1)));
  }
  column(c, "x", x, x_unit, "Delta E / L^d_f (the seed's collapse variable), one per ccdf_energy_drop point");
  column(c, "ccdf", g.energy.probability, "1", "P(>= Delta E), unscaled");
  column(c, "ccdf_scaled", scaled, "d_m^(d_f (tau - 1))", "L^(d_f (tau - 1)) P(>= Delta E)");
  std::vector<double> dx, dy, de;
  const double amp = std::pow(g.box_length_dm, f.d_f * f.tau);
  for (std::size_t i = 0; i < g.density.size.size(); ++i) {
    dx.push_back(g.density.size[i] / scale);
    dy.push_back(g.density.density[i] * amp);
    de.push_back(g.density.error[i] * amp);
  }
  const std::string y_unit = fmt::format("d_m^(d_f tau) / ({})", energy_unit());
  column(c, "density_x", dx, x_unit, "Delta E / L^d_f at the density bins");
  column(c, "density_scaled", dy, y_unit, "L^(d_f tau) P(Delta E), the collapsed density");
  column(c, "density_scaled_error", de, y_unit, "Poisson error of density_scaled");
}

// The seed's collapse (docs/physics.md section 6): Delta E / L^d_f at the seed's
// d_f (1.5 in 3D, 1.2 in 2D), fit or no fit, so the figure can always be drawn.
void write_seed_collapse(hid_t group, const SizeGroup& g, int d) {
  const double seed_d_f = d == 3 ? 1.5 : 1.2;
  const io::h5::Group c = io::h5::create_group(group, "collapsed_seed");
  io::h5::write_attribute(c, "d_f", seed_d_f);
  std::vector<double> x;
  for (double e : g.energy.value) x.push_back(e / std::pow(g.box_length_dm, seed_d_f));
  column(c, "x", x, fmt::format("{} / d_m^{}", energy_unit(), seed_d_f), "Delta E / L^d_f at the seed's d_f");
  column(c, "ccdf", g.energy.probability, "1", "P(>= Delta E)");
}

void write_size(hid_t route_group, std::size_t k, const SizeGroup& g, const RouteResult& r, const FitNumbers& f) {
  const io::h5::Group group = io::h5::create_group(route_group, fmt::format("L_{}", k));
  io::h5::write_attribute(group, "box_length", g.box_length_dm);
  io::h5::write_attribute(group, "box_length_unit", length_unit());
  io::h5::write_attribute(group, "box_length_code", g.box_length);
  io::h5::write_attribute(group, "box_length_code_unit", std::string("2 R_S"));
  io::h5::write_attribute(group, "runs", static_cast<std::int64_t>(g.runs.size()));
  io::h5::write_attribute(group, "events", static_cast<std::int64_t>(g.events.size()));
  std::vector<std::string> files;
  for (std::size_t i : g.runs) files.push_back(r.runs[i].path.string());
  strings(group, "files", files);

  write_catalogue(group, "catalogue", g.events);
  int_column(io::h5::open_group(group, "catalogue"), "run", g.event_run, "index",
             "index of the event's run in /fssa/<route>/runs");

  const io::h5::Group ce = io::h5::create_group(group, "ccdf_energy_drop");
  column(ce, "energy_drop", g.energy.value, energy_unit(), "distinct energy drops Delta E, ascending");
  column(ce, "probability", g.energy.probability, "1", "fraction of events with a drop >= energy_drop");
  const io::h5::Group cs = io::h5::create_group(group, "ccdf_stress_drop");
  column(cs, "stress_drop", g.stress.value, stress_unit(r.dimension),
         "distinct stress drops Delta sigma, ascending (negative ones included)");
  column(cs, "probability", g.stress.probability, "1", "fraction of events with a drop >= stress_drop");
  const io::h5::Group dd = io::h5::create_group(group, "density_energy_drop");
  column(dd, "energy_drop", g.density.size, energy_unit(), "geometric centre of the log bin");
  column(dd, "density", g.density.density, "1 / (" + energy_unit() + ")", "count / (events * bin width)");
  column(dd, "error", g.density.error, "1 / (" + energy_unit() + ")", "sqrt(count) / (events * bin width)");
  std::vector<std::int64_t> counts(g.density.count.begin(), g.density.count.end());
  int_column(dd, "count", counts, "events", "events in the bin");
  if (r.fit) write_collapsed(group, g, f);
  write_seed_collapse(group, g, r.dimension);
}

void write_scan(hid_t route_group, const std::vector<ScanPoint>& scan, const Units& units) {
  const io::h5::Group g = io::h5::create_group(route_group, "threshold_scan");
  io::h5::write_attribute(
      g, "description",
      std::string(
          "point fits (no bootstrap) at common cuts multiple x the largest steady noise; d_f_ccdf_own: the seed's "
          "estimator at per-run cuts multiple x each run's own noise"));
  auto col = [&](const char* name, auto member, const std::string& unit, const std::string& what) {
    std::vector<double> v;
    for (const ScanPoint& p : scan) v.push_back(member(p));
    column(g, name, v, unit, what);
  };
  auto icol = [&](const char* name, auto member, const std::string& what) {
    std::vector<std::int64_t> v;
    for (const ScanPoint& p : scan) v.push_back(static_cast<std::int64_t>(member(p)));
    int_column(g, name, v, "events", what);
  };
  col(
      "multiple", [](const ScanPoint& p) { return p.multiple; }, "1", "of the largest steady noise");
  col(
      "threshold", [&](const ScanPoint& p) { return units.energy(p.threshold); }, energy_unit(), "the common cut");
  col(
      "merge_rise", [](const ScanPoint& p) { return p.merge_rise; }, "1",
      "drops joined across rises below this x each run's noise; 0: not merged");
  icol(
      "events", [](const ScanPoint& p) { return p.events; }, "events above the common cut");
  icol(
      "own_events", [](const ScanPoint& p) { return p.own_events; }, "events above the per-run cuts");
  col(
      "tau", [](const ScanPoint& p) { return p.tau; }, "1", "joint fit at the common cut");
  col(
      "d_f", [](const ScanPoint& p) { return p.d_f; }, "1", "joint fit at the common cut");
  col(
      "collapse_quality", [](const ScanPoint& p) { return p.quality; }, "1", "joint fit at the common cut");
  col(
      "d_f_ccdf", [](const ScanPoint& p) { return p.d_f_ccdf; }, "1", "the seed's estimator at the common cut");
  col(
      "d_f_ccdf_own", [](const ScanPoint& p) { return p.d_f_ccdf_own; }, "1",
      "the seed's estimator at the per-run cuts");
}

void write_route(hid_t file, const RouteResult& r, const std::vector<MeasuredSpectrum>& measured) {
  const io::h5::Group group = io::h5::create_group(file, "/fssa/" + r.route, /*track_attribute_order=*/true);
  const FitNumbers f = fit_numbers(r);
  const CombinedExponent m = combine_measured(measured, r.route);
  io::h5::write_attribute(group, "dimension", r.dimension);
  io::h5::write_attribute(group, "mean_diameter", r.units.d_m);
  io::h5::write_attribute(group, "sizes", static_cast<std::int64_t>(r.sizes.size()));
  io::h5::write_attribute(group, "runs", static_cast<std::int64_t>(r.runs.size()));
  io::h5::write_attribute(group, "events", static_cast<std::int64_t>(event_count(r)));
  io::h5::write_attribute(group, "fit_status", r.fit ? std::string("ok") : r.fit_message);
  io::h5::write_attribute(group, "tau", f.tau);
  io::h5::write_attribute(group, "tau_ci_low", f.tau_lo);
  io::h5::write_attribute(group, "tau_ci_high", f.tau_hi);
  io::h5::write_attribute(group, "d_f", f.d_f);
  io::h5::write_attribute(group, "d_f_ci_low", f.d_f_lo);
  io::h5::write_attribute(group, "d_f_ci_high", f.d_f_hi);
  io::h5::write_attribute(group, "collapse_quality", f.quality);
  io::h5::write_attribute(group, "collapse_points", static_cast<std::int64_t>(r.fit ? r.fit->best.points_used : 0));
  io::h5::write_attribute(group, "bootstrap_successes",
                          static_cast<std::int64_t>(r.fit ? r.fit->bootstrap.tau.size() : 0));
  io::h5::write_attribute(group, "bootstrap_failures",
                          static_cast<std::int64_t>(r.fit ? r.fit->bootstrap.failures : 0));
  io::h5::write_attribute(group, "d_f_ccdf", f.d_f_ccdf);
  io::h5::write_attribute(group, "d_f_ccdf_ci_low", f.d_f_ccdf_lo);
  io::h5::write_attribute(group, "d_f_ccdf_ci_high", f.d_f_ccdf_hi);
  io::h5::write_attribute(group, "ccdf_distance", f.ccdf_distance);
  io::h5::write_attribute(group, "ccdf_bootstrap_successes",
                          static_cast<std::int64_t>(r.ccdf_fit ? r.ccdf_fit->bootstrap.d_f.size() : 0));
  io::h5::write_attribute(group, "predicted_spectrum_exponent", r.predicted.value);
  io::h5::write_attribute(group, "predicted_spectrum_exponent_ci_low", r.predicted.low);
  io::h5::write_attribute(group, "predicted_spectrum_exponent_ci_high", r.predicted.high);
  io::h5::write_attribute(group, "predicted_spectrum_exponent_ccdf", r.predicted_ccdf.value);
  io::h5::write_attribute(group, "predicted_spectrum_exponent_ccdf_ci_low", r.predicted_ccdf.low);
  io::h5::write_attribute(group, "predicted_spectrum_exponent_ccdf_ci_high", r.predicted_ccdf.high);
  io::h5::write_attribute(group, "drop_threshold", r.units.energy(r.drop_threshold));
  io::h5::write_attribute(group, "drop_threshold_multiple", r.threshold_multiple);
  io::h5::write_attribute(group, "largest_noise", r.units.energy(r.largest_noise));
  io::h5::write_attribute(group, "measured_spectrum_exponent", m.value);
  io::h5::write_attribute(group, "measured_spectrum_exponent_stderr", m.stderr_);
  io::h5::write_attribute(group, "measured_spectrum_files", static_cast<std::int64_t>(m.files));
  io::h5::write_attribute(group, "measured_spectrum_box_length", r.units.length(m.box_length));
  io::h5::write_attribute(group, "units", std::string("tau, d_f, exponents, quality: 1 (dimensionless)"));

  const io::h5::Group runs = io::h5::create_group(group, "runs");
  std::vector<std::string> files;
  std::vector<double> lengths, thresholds, noise, own;
  std::vector<std::int64_t> events, own_events;
  for (const RunEvents& run : r.runs) {
    files.push_back(run.path.string());
    lengths.push_back(r.units.length(run.box_length));
    thresholds.push_back(r.units.energy(run.threshold));
    noise.push_back(r.units.energy(run.noise));
    own.push_back(r.units.energy(run.own_threshold));
    events.push_back(static_cast<std::int64_t>(run.events.size()));
    own_events.push_back(static_cast<std::int64_t>(own_threshold_events(run).size()));
  }
  strings(runs, "file", files);
  column(runs, "box_length", lengths, length_unit(), "L of the run");
  int_column(runs, "events", events, "events", "events of the run in the steady state");
  column(runs, "drop_threshold", thresholds, energy_unit(),
         "MD: the common energy-drop threshold of the joint fit; AQS: 0");
  column(runs, "noise", noise, energy_unit(), "MD: median |U(i+1) - U(i)| over the steady window; AQS: 0");
  column(runs, "own_threshold", own, energy_unit(),
         "MD: the run's own cut, relative threshold x noise (the seed's estimator); AQS: 0");
  int_column(runs, "own_threshold_events", own_events, "events", "events of the run above its own cut");
  column(group, "energy_bin_edges", r.edges, energy_unit(), "log-bin edges of the Delta E densities");
  const io::h5::Group boot = io::h5::create_group(group, "bootstrap");
  column(boot, "tau", r.fit ? r.fit->bootstrap.tau : std::vector<double>{}, "1", "tau of each bootstrap refit");
  column(boot, "d_f", r.fit ? r.fit->bootstrap.d_f : std::vector<double>{}, "1", "d_f of each bootstrap refit");
  column(boot, "d_f_ccdf", r.ccdf_fit ? r.ccdf_fit->bootstrap.d_f : std::vector<double>{}, "1",
         "d_f of each bootstrap refit of the seed's CCDF collapse");
  if (!r.scan.empty()) write_scan(group, r.scan, r.units);
  for (std::size_t k = 0; k < r.sizes.size(); ++k) write_size(group, k, r.sizes[k], r, f);
}

void write_all(hid_t file, const FssaReport& rep) {
  const io::h5::Group top = io::h5::create_group(file, "/fssa", /*track_attribute_order=*/true);
  std::vector<std::string> routes;
  for (const auto& r : rep.routes) routes.push_back(r.route);
  io::h5::write_attribute(top, "format_version",
                          fmt::format("{}.{}", io::kFormatMajor, io::kFormatMinor));  // io/format_version.hpp
  strings(top, "routes", routes);
  io::h5::write_attribute(top, "primary_route", routes.front());
  io::h5::write_attribute(top, "dimension", rep.routes.front().dimension);
  io::h5::write_attribute(top, "mean_diameter", rep.routes.front().units.d_m);  // d_m in code lengths: the length unit
  io::h5::write_attribute(top, "confidence", rep.options.confidence);
  io::h5::write_attribute(top, "bootstrap_replicates", rep.options.bootstrap);
  io::h5::write_attribute(top, "bootstrap_seed", static_cast<std::int64_t>(rep.options.seed));
  io::h5::write_attribute(top, "bins_per_decade", rep.options.fit.bins_per_decade);
  io::h5::write_attribute(top, "min_bin_count", static_cast<std::int64_t>(rep.options.fit.min_count));
  io::h5::write_attribute(top, "fit_min_size", rep.options.fit.fit_min_size);
  io::h5::write_attribute(top, "fit_min_size_unit", energy_unit());
  io::h5::write_attribute(top, "steady_strain", rep.load.steady_strain);
  io::h5::write_attribute(top, "bootstrap_blocks", static_cast<std::int64_t>(rep.options.blocks));
  io::h5::write_attribute(top, "drop_threshold_absolute", rep.options.threshold.absolute.value_or(kNaN));
  io::h5::write_attribute(top, "drop_threshold_absolute_unit",
                          std::string("k_s (2 R_S)^2 (code units, as in the run files)"));
  io::h5::write_attribute(top, "drop_threshold_multiple",
                          rep.options.threshold.absolute ? kNaN : rep.options.threshold.multiple);
  io::h5::write_attribute(top, "drop_threshold_relative", rep.load.relative_threshold);
  io::h5::write_attribute(top, "merge_rise", rep.load.merge_rise);
  io::h5::write_attribute(top, "threshold_scan_multiples", rep.options.threshold.scan);
  io::h5::write_attribute(top, "units",
                          fmt::format("lengths {}, energies {}, stresses {} (docs/physics.md section 1); "
                                      "catalogue groups keep the run files' code units",
                                      length_unit(), energy_unit(), stress_unit(rep.routes.front().dimension)));
  const io::h5::Group prov = io::h5::create_group(file, "/fssa/provenance", true);
  for (const auto& [k, v] : rep.provenance) io::h5::write_attribute(prov, k, v);
  const io::h5::Group inputs = io::h5::create_group(file, "/fssa/inputs");
  strings(inputs, "run_files", names(rep.run_files));
  strings(inputs, "analysis_files", names(rep.analysis_files));
  for (const auto& r : rep.routes) write_route(file, r, rep.measured);
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void put_route(nlohmann::json& j, const std::string& prefix, const RouteResult& r,
               const std::vector<MeasuredSpectrum>& measured) {
  const FitNumbers f = fit_numbers(r);
  const CombinedExponent m = combine_measured(measured, r.route);
  j[prefix + "d_f"] = number(f.d_f);
  j[prefix + "d_f_ci_low"] = number(f.d_f_lo);
  j[prefix + "d_f_ci_high"] = number(f.d_f_hi);
  j[prefix + "tau"] = number(f.tau);
  j[prefix + "tau_ci_low"] = number(f.tau_lo);
  j[prefix + "tau_ci_high"] = number(f.tau_hi);
  j[prefix + "collapse_quality"] = number(f.quality);
  nlohmann::json sizes = nlohmann::json::array();
  for (const auto& g : r.sizes)
    sizes.push_back({{"box_length", g.box_length_dm}, {"runs", g.runs.size()}, {"events", g.events.size()}});
  j[prefix + "events_per_size"] = sizes;
  j[prefix + "d_f_ccdf"] = number(f.d_f_ccdf);
  j[prefix + "d_f_ccdf_ci_low"] = number(f.d_f_ccdf_lo);
  j[prefix + "d_f_ccdf_ci_high"] = number(f.d_f_ccdf_hi);
  j[prefix + "predicted_spectrum_exponent"] = number(r.predicted.value);
  j[prefix + "predicted_spectrum_exponent_ci_low"] = number(r.predicted.low);
  j[prefix + "predicted_spectrum_exponent_ci_high"] = number(r.predicted.high);
  j[prefix + "predicted_spectrum_exponent_ccdf"] = number(r.predicted_ccdf.value);
  j[prefix + "predicted_spectrum_exponent_ccdf_ci_low"] = number(r.predicted_ccdf.low);
  j[prefix + "predicted_spectrum_exponent_ccdf_ci_high"] = number(r.predicted_ccdf.high);
  j[prefix + "drop_threshold"] = number(r.units.energy(r.drop_threshold));
  j[prefix + "drop_threshold_multiple"] = number(r.threshold_multiple);
  nlohmann::json scan = nlohmann::json::array();
  for (const ScanPoint& p : r.scan)
    scan.push_back({{"threshold", number(r.units.energy(p.threshold))},
                    {"multiple", p.multiple},
                    {"merge_rise", p.merge_rise},
                    {"events", p.events},
                    {"own_events", p.own_events},
                    {"tau", number(p.tau)},
                    {"d_f", number(p.d_f)},
                    {"collapse_quality", number(p.quality)},
                    {"d_f_ccdf", number(p.d_f_ccdf)},
                    {"d_f_ccdf_own", number(p.d_f_ccdf_own)}});
  j[prefix + "threshold_scan"] = scan;
  j[prefix + "measured_spectrum_exponent"] = number(m.value);
  j[prefix + "measured_spectrum_exponent_stderr"] = number(m.stderr_);
  j[prefix + "measured_spectrum_box_length"] = number(r.units.length(m.box_length));
  nlohmann::json trend = nlohmann::json::array();
  for (const CombinedExponent& e : measured_by_size(measured, r.route))
    trend.push_back({{"box_length", number(r.units.length(e.box_length))},
                     {"exponent", number(e.value)},
                     {"exponent_stderr", number(e.stderr_)},
                     {"files", e.files}});
  j[prefix + "measured_spectrum_by_size"] = trend;
  j[prefix + "fit_status"] = r.fit ? std::string("ok") : r.fit_message;
}

std::string cell(double v, const char* fmt_spec = "{:.4g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(fmt_spec), v) : std::string("-");
}

}  // namespace

void write_fssa_file(const std::filesystem::path& path, const FssaReport& report, bool overwrite) {
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec))
    throw io::IoError(fmt::format("'{}' exists; pass --overwrite to replace it", path.string()));
  io::write_atomically(path, [&](const std::filesystem::path& tmp) {
    io::h5::File file = io::h5::create_file(tmp, /*truncate=*/true);
    write_all(file, report);
    if (!file.close()) throw io::IoError(fmt::format("cannot close '{}'", path.string()));
  });
}

nlohmann::json fssa_summary(const FssaReport& report) {
  nlohmann::json j;
  const RouteResult& primary = report.routes.front();
  put_route(j, "", primary, report.measured);
  j["route"] = primary.route;
  nlohmann::json routes = nlohmann::json::array();
  for (const auto& r : report.routes) routes.push_back(r.route);
  j["routes"] = routes;
  if (report.routes.size() > 1)
    for (const auto& r : report.routes) put_route(j, r.route + "_", r, report.measured);
  j["dimension"] = primary.dimension;
  j["confidence"] = report.options.confidence;
  j["bootstrap_replicates"] = report.options.bootstrap;
  j["bootstrap_seed"] = report.options.seed;
  j["bootstrap_blocks"] = report.options.blocks;
  j["relative_threshold"] = report.load.relative_threshold;
  j["merge_rise"] = report.load.merge_rise;
  j["mean_diameter"] = primary.units.d_m;
  j["units"] = {{"box_length", length_unit()}, {"energy_drop", energy_unit()}, {"exponents", "1"}};
  return j;
}

std::string fssa_table(const FssaReport& report) {
  std::string out;
  for (const auto& r : report.routes) {
    out += fmt::format("{} ({}D): {} runs\n", r.route, r.dimension, r.runs.size());
    out += fmt::format("  {:>10} {:>5} {:>8} {:>14} {:>14} {:>14}\n", "L [d_m]", "runs", "events", "<dE> [k_s d_m^2]",
                       "max dE", "<dsigma>");
    for (const auto& g : r.sizes) {
      double mean_e = 0, max_e = 0, mean_s = 0;
      for (std::size_t i = 0; i < g.events.size(); ++i) {
        mean_e += r.units.energy(g.events.energy_drop[i]);
        max_e = std::max(max_e, r.units.energy(g.events.energy_drop[i]));
        mean_s += r.units.stress(g.events.stress_drop[i], r.dimension);
      }
      const double n = static_cast<double>(g.events.size());
      out +=
          fmt::format("  {:>10.4g} {:>5} {:>8} {:>14} {:>14} {:>14}\n", g.box_length_dm, g.runs.size(), g.events.size(),
                      cell(n > 0 ? mean_e / n : kNaN), cell(n > 0 ? max_e : kNaN), cell(n > 0 ? mean_s / n : kNaN));
    }
    out += fmt::format("  (dsigma in {})\n", stress_unit(r.dimension));
    const FitNumbers f = fit_numbers(r);
    const CombinedExponent m = combine_measured(report.measured, r.route);
    const int pct = static_cast<int>(std::lround(100 * report.options.confidence));
    if (r.fit) {
      out += fmt::format("  tau = {} [{}, {}]   d_f = {} [{}, {}]   ({}% bootstrap, {} refits)   collapse quality {}\n",
                         cell(f.tau), cell(f.tau_lo), cell(f.tau_hi), cell(f.d_f), cell(f.d_f_lo), cell(f.d_f_hi), pct,
                         r.fit->bootstrap.tau.size(), cell(f.quality, "{:.3g}"));
    } else {
      out += fmt::format("  no collapse fit: {}\n", r.fit_message);
    }
    if (std::isfinite(r.drop_threshold))
      out +=
          fmt::format("  (joint fit over one drop threshold {} k_s d_m^2{})\n", cell(r.units.energy(r.drop_threshold)),
                      std::isfinite(r.threshold_multiple)
                          ? fmt::format(" = {:g} x the largest steady median |dU|", r.threshold_multiple)
                          : std::string());
    if (r.ccdf_fit)
      out += fmt::format("  seed's CCDF collapse (per-run thresholds): d_f_ccdf = {} [{}, {}]\n", cell(f.d_f_ccdf),
                         cell(f.d_f_ccdf_lo), cell(f.d_f_ccdf_hi));
    if (!r.scan.empty()) {
      out += fmt::format("  threshold scan: {:>8} {:>12} {:>8} {:>7} {:>7} {:>8} {:>9} {:>9}\n", "x median", "cut",
                         "events", "tau", "d_f", "quality", "d_f_ccdf", "ccdf_own");
      for (const ScanPoint& p : r.scan)
        out += fmt::format("  {:>14} {:>8g} {:>12} {:>8} {:>7} {:>7} {:>8} {:>9} {:>9}\n",
                           p.merge_rise > 0 ? fmt::format("merged {:g}", p.merge_rise) : std::string(), p.multiple,
                           cell(r.units.energy(p.threshold)), p.events, cell(p.tau, "{:.3f}"), cell(p.d_f, "{:.3f}"),
                           cell(p.quality, "{:.3g}"), cell(p.d_f_ccdf, "{:.3f}"), cell(p.d_f_ccdf_own, "{:.3f}"));
    }
    out += fmt::format(
        "  E(k) exponent: predicted d - 1 - d_f = {} [{}, {}]   seed's (CCDF) {} [{}, {}]   measured = {}{}\n",
        cell(r.predicted.value), cell(r.predicted.low), cell(r.predicted.high), cell(r.predicted_ccdf.value),
        cell(r.predicted_ccdf.low), cell(r.predicted_ccdf.high), cell(m.value),
        std::isfinite(m.stderr_) ? fmt::format(" +- {:.2g}", m.stderr_) : std::string());
  }
  return out;
}

}  // namespace granflow::avalanche
