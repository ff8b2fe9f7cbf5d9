// energy_drops and collapse: fssa's drop detection on an energy series and
// its two collapses (the joint tau, d_f fit at one common threshold and the
// reference study's CCDF collapse at per-run thresholds) on catalogues, by
// the same functions `granflow fssa` calls on run files.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "arrays.hpp"
#include "avalanche/fssa.hpp"
#include "avalanche/fssa_checks.hpp"
#include "avalanche/md_events.hpp"
#include "avalanche/run_events.hpp"
#include "bindings.hpp"
#include "config/config.hpp"
#include "errors.hpp"

namespace granflow::python {

namespace {

using namespace pybind11::literals;
namespace av = granflow::avalanche;

std::vector<double> column(const py::object& value, const std::string& name) {
  const auto a = float64_array(value, name, 1);
  return {a.data(), a.data() + a.shape(0)};
}

py::dict catalogue_dict(const av::EventCatalogue& c) {
  return py::dict("step"_a = to_numpy(c.step), "strain"_a = to_numpy(c.strain),
                  "energy_drop"_a = to_numpy(c.energy_drop), "stress_drop"_a = to_numpy(c.stress_drop),
                  "duration"_a = to_numpy(c.duration), "strain_span"_a = to_numpy(c.strain_span),
                  "moved_particles"_a = to_numpy(c.moved_particles),
                  "participation_ratio"_a = to_numpy(c.participation_ratio),
                  "radius_of_gyration"_a = to_numpy(c.radius_of_gyration));
}

// A catalogue from a dict of columns (energy_drops' output, an AQS run's
// tables["events"]); columns a route cannot measure may be left out.
av::EventCatalogue catalogue_of(const py::dict& d, const std::string& name) {
  if (!d.contains("energy_drop") || !d.contains("strain"))
    refuse(fmt::format("{} needs the columns energy_drop and strain", name));
  av::EventCatalogue c;
  c.energy_drop = column(d["energy_drop"], name + "['energy_drop']");
  c.strain = column(d["strain"], name + "['strain']");
  const std::size_t n = c.energy_drop.size();
  const auto doubles = [&](const char* key, std::vector<double>& out) {
    out = d.contains(key) ? column(d[key], fmt::format("{}['{}']", name, key)) : std::vector<double>(n, std::nan(""));
  };
  const auto counts = [&](const char* key, std::vector<std::int64_t>& out, std::int64_t missing) {
    out = d.contains(key) ? py::cast<std::vector<std::int64_t>>(d[key]) : std::vector<std::int64_t>(n, missing);
  };
  doubles("stress_drop", c.stress_drop);
  doubles("duration", c.duration);
  doubles("strain_span", c.strain_span);
  doubles("participation_ratio", c.participation_ratio);
  doubles("radius_of_gyration", c.radius_of_gyration);
  counts("step", c.step, 0);
  counts("moved_particles", c.moved_particles, -1);
  try {
    c.check_consistent();
  } catch (const std::invalid_argument&) {
    refuse(fmt::format("{}: its columns differ in length", name));
  }
  return c;
}

py::dict energy_drops(const py::object& strain, const py::object& potential_energy, const py::object& shear_stress,
                      const py::object& step, const py::object& time, double steady_strain, double relative_threshold,
                      double merge_rise) {
  av::EnergySeries s;
  s.strain = column(strain, "strain");
  s.potential_energy = column(potential_energy, "potential_energy");
  const std::size_t n = s.strain.size();
  if (s.potential_energy.size() != n)
    refuse(fmt::format("potential_energy has {} samples but strain {}; they must agree", s.potential_energy.size(), n));
  const auto optional_column = [&](const py::object& v, const char* name, double fill) {
    std::vector<double> c = v.is_none() ? std::vector<double>(n, fill) : column(v, name);
    if (c.size() != n) refuse(fmt::format("{} has {} samples but strain {}; they must agree", name, c.size(), n));
    return c;
  };
  s.shear_stress = optional_column(shear_stress, "shear_stress", 0.0);  // no stress: drops of 0, reported as NaN
  s.time = optional_column(time, "time", std::nan(""));
  if (step.is_none()) {
    for (std::size_t i = 0; i < n; ++i) s.step.push_back(std::int64_t(i));
  } else {
    s.step = py::cast<std::vector<std::int64_t>>(step);
    if (s.step.size() != n) refuse(fmt::format("step has {} samples but strain {}; they must agree", s.step.size(), n));
  }
  av::LoadOptions load;
  load.steady_strain = steady_strain;
  load.relative_threshold = relative_threshold;
  load.merge_rise = merge_rise;
  av::check_fssa_options(load, av::FssaOptions{}, true);
  av::RunEvents run;
  run.route = "md";
  {
    py::gil_scoped_release released;
    av::detect_md_events(run, s, load);  // std::invalid_argument (a ValueError) for a non-finite sample
  }
  if (shear_stress.is_none())
    for (auto* c : {&run.drops, &run.events, &run.drops_unmerged})
      for (double& x : c->stress_drop) x = std::nan("");
  py::dict out("route"_a = "md", "noise"_a = run.noise, "own_threshold"_a = run.own_threshold,
               "threshold"_a = run.threshold, "strain_start"_a = run.strain_start, "strain_end"_a = run.strain_end,
               "drops"_a = catalogue_dict(run.drops), "events"_a = catalogue_dict(run.events));
  if (merge_rise > 0) out["drops_unmerged"] = catalogue_dict(run.drops_unmerged);
  return out;
}

// One run of collapse's input: energy_drops' dict (md) or an AQS catalogue,
// with box_length added.
av::RunEvents run_of(const py::handle& item, std::size_t index, int dimension, double mean_diameter) {
  const std::string name = fmt::format("runs[{}]", index);
  if (!py::isinstance<py::dict>(item)) throw py::type_error(fmt::format("{} must be a dict", name));
  const py::dict d = py::reinterpret_borrow<py::dict>(item);
  if (!d.contains("box_length")) refuse(fmt::format("{} needs box_length, the run's L [2 R_S]", name));
  av::RunEvents r;
  r.path = d.contains("path") ? py::str(d["path"]).cast<std::string>() : name;
  r.route = d.contains("route") ? py::str(d["route"]).cast<std::string>() : std::string("md");
  if (r.route != "md" && r.route != "aqs")
    refuse(fmt::format("{}: route must be 'md' or 'aqs', got '{}'", name, r.route));
  r.dimension = dimension;
  r.mean_diameter = mean_diameter;
  r.box_length = d["box_length"].cast<double>();
  if (!(std::isfinite(r.box_length) && r.box_length > 0))
    refuse(fmt::format("{}: box_length must be positive, got {:g}", name, r.box_length));
  if (d.contains("particles")) r.particles = d["particles"].cast<std::int64_t>();
  if (!d.contains("events")) refuse(fmt::format("{} needs events (energy_drops' output, or an AQS catalogue)", name));
  r.events = catalogue_of(d["events"].cast<py::dict>(), name + "['events']");
  if (r.route == "md") {
    for (const char* key : {"drops", "noise", "own_threshold", "threshold", "strain_start", "strain_end"})
      if (!d.contains(key)) refuse(fmt::format("{}: an md run needs '{}' (pass energy_drops' output)", name, key));
    r.drops = catalogue_of(d["drops"].cast<py::dict>(), name + "['drops']");
    r.noise = d["noise"].cast<double>();
    r.own_threshold = d["own_threshold"].cast<double>();
    r.threshold = d["threshold"].cast<double>();
  } else {
    r.drops = r.events;
  }
  r.strain_start = d.contains("strain_start") ? d["strain_start"].cast<double>() : 0.0;
  r.strain_end = d.contains("strain_end") ? d["strain_end"].cast<double>() : 0.0;
  if (!d.contains("strain_end"))
    for (double s : r.events.strain) r.strain_end = std::max(r.strain_end, s);
  return r;
}

py::dict size_dict(const av::SizeGroup& g) {
  return py::dict("box_length"_a = g.box_length_dm, "box_length_code"_a = g.box_length, "runs"_a = g.runs,
                  "catalogue"_a = catalogue_dict(g.events), "event_run"_a = to_numpy(g.event_run),
                  "ccdf_energy_drop"_a = py::dict("energy_drop"_a = to_numpy(g.energy.value),
                                                  "probability"_a = to_numpy(g.energy.probability)),
                  "ccdf_stress_drop"_a = py::dict("stress_drop"_a = to_numpy(g.stress.value),
                                                  "probability"_a = to_numpy(g.stress.probability)),
                  "density_energy_drop"_a =
                      py::dict("energy_drop"_a = to_numpy(g.density.size), "density"_a = to_numpy(g.density.density),
                               "error"_a = to_numpy(g.density.error), "count"_a = g.density.count));
}

// Energies in k_s d_m^2 and lengths in d_m, as fssa's output file has them.
py::dict route_dict(const av::RouteResult& r) {
  const double nan = std::nan("");
  py::dict out("route"_a = r.route, "dimension"_a = r.dimension, "mean_diameter"_a = r.units.d_m,
               "fit_message"_a = r.fit_message, "energy_bin_edges"_a = to_numpy(r.edges),
               "drop_threshold"_a = r.units.energy(r.drop_threshold),
               "drop_threshold_multiple"_a = r.threshold_multiple, "largest_noise"_a = r.units.energy(r.largest_noise),
               "predicted_spectrum_exponent"_a = r.predicted.value,
               "predicted_spectrum_exponent_ci"_a = py::make_tuple(r.predicted.low, r.predicted.high),
               "predicted_spectrum_exponent_ccdf"_a = r.predicted_ccdf.value,
               "predicted_spectrum_exponent_ccdf_ci"_a = py::make_tuple(r.predicted_ccdf.low, r.predicted_ccdf.high));
  const auto& f = r.fit;
  out["tau"] = f ? f->best.tau : nan;
  out["d_f"] = f ? f->best.d_f : nan;
  out["collapse_quality"] = f ? f->best.quality : nan;
  out["collapse_points"] = f ? f->best.points_used : 0;
  out["tau_ci"] = f ? py::make_tuple(f->bootstrap.tau_low, f->bootstrap.tau_high) : py::make_tuple(nan, nan);
  out["d_f_ci"] = f ? py::make_tuple(f->bootstrap.d_f_low, f->bootstrap.d_f_high) : py::make_tuple(nan, nan);
  out["bootstrap"] = py::dict("tau"_a = to_numpy(f ? f->bootstrap.tau : std::vector<double>{}),
                              "d_f"_a = to_numpy(f ? f->bootstrap.d_f : std::vector<double>{}),
                              "failures"_a = f ? f->bootstrap.failures : 0);
  const auto& c = r.ccdf_fit;
  out["d_f_ccdf"] = c ? c->best.d_f : nan;
  out["ccdf_distance"] = c ? c->best.distance : nan;
  out["d_f_ccdf_ci"] = c ? py::make_tuple(c->bootstrap.d_f_low, c->bootstrap.d_f_high) : py::make_tuple(nan, nan);
  out["bootstrap_ccdf"] = py::dict("d_f"_a = to_numpy(c ? c->bootstrap.d_f : std::vector<double>{}),
                                   "failures"_a = c ? c->bootstrap.failures : 0);
  py::list sizes;
  for (const av::SizeGroup& g : r.sizes) sizes.append(size_dict(g));
  out["sizes"] = sizes;
  py::list scan;
  for (const av::ScanPoint& p : r.scan)
    scan.append(py::dict("multiple"_a = p.multiple, "threshold"_a = p.threshold, "merge_rise"_a = p.merge_rise,
                         "events"_a = p.events, "own_events"_a = p.own_events, "tau"_a = p.tau, "d_f"_a = p.d_f,
                         "collapse_quality"_a = p.quality, "d_f_ccdf"_a = p.d_f_ccdf,
                         "d_f_ccdf_own"_a = p.d_f_ccdf_own));
  out["threshold_scan"] = scan;
  return out;
}

py::dict collapse(const py::list& runs, int dimension, double mean_diameter, std::optional<double> threshold,
                  double threshold_multiple, std::vector<double> scan, int bootstrap, std::size_t bootstrap_blocks,
                  std::uint64_t seed, double confidence, int bins_per_decade, std::size_t min_bin_count,
                  double fit_min_size, double merge_rise) {
  if (dimension != 2 && dimension != 3) refuse(fmt::format("dimension must be 2 or 3, got {}", dimension));
  if (!(std::isfinite(mean_diameter) && mean_diameter > 0))
    refuse(fmt::format("mean_diameter must be positive, got {:g}", mean_diameter));
  if (py::len(runs) == 0) throw UsageError("give at least one run");
  av::FssaOptions o;
  o.threshold.absolute = threshold;
  o.threshold.multiple = threshold_multiple;
  o.threshold.scan = std::move(scan);
  o.bootstrap = bootstrap;
  o.blocks = bootstrap_blocks;
  o.seed = seed;
  o.confidence = confidence;
  o.fit.bins_per_decade = bins_per_decade;
  o.fit.min_count = min_bin_count;
  o.fit.fit_min_size = fit_min_size;
  o.merge_rise = merge_rise;
  av::LoadOptions load;
  load.merge_rise = merge_rise;
  av::check_fssa_options(load, o, false);
  std::vector<av::RunEvents> loaded;
  for (std::size_t i = 0; i < py::len(runs); ++i) loaded.push_back(run_of(runs[i], i, dimension, mean_diameter));
  std::vector<av::RouteResult> results;
  {
    py::gil_scoped_release released;
    for (auto& route : av::split_by_route(std::move(loaded))) results.push_back(av::analyse_route(std::move(route), o));
  }
  py::dict out;
  for (const av::RouteResult& r : results) out[py::str(r.route)] = route_dict(r);
  return out;
}

}  // namespace

void bind_avalanche(py::module_& m) {
  m.def("energy_drops", &energy_drops, py::arg("strain"), py::arg("potential_energy"),
        py::arg("shear_stress") = py::none(), py::arg("step") = py::none(), py::arg("time") = py::none(), py::kw_only(),
        py::arg("steady_strain") = Config{}.output.steady_strain,
        py::arg("relative_threshold") = av::LoadOptions{}.relative_threshold,
        py::arg("merge_rise") = av::LoadOptions{}.merge_rise,
        "The energy-drop catalogue of an MD energy series, as granflow fssa finds it in a run file's\n"
        "/granflow/series: drops (every steady drop, strain > steady_strain), events (those above\n"
        "relative_threshold x noise, the median |dU|), noise, thresholds and the steady window. Without\n"
        "shear_stress the stress drops are NaN. The dict, with box_length added, is a run of collapse().");
  const av::FssaOptions d;
  m.def("collapse", &collapse, py::arg("runs"), py::kw_only(), py::arg("dimension"), py::arg("mean_diameter"),
        py::arg("threshold") = py::none(), py::arg("threshold_multiple") = d.threshold.multiple,
        py::arg("scan") = d.threshold.scan, py::arg("bootstrap") = d.bootstrap, py::arg("bootstrap_blocks") = d.blocks,
        py::arg("seed") = d.seed, py::arg("confidence") = d.confidence,
        py::arg("bins_per_decade") = d.fit.bins_per_decade, py::arg("min_bin_count") = d.fit.min_count,
        py::arg("fit_min_size") = d.fit.fit_min_size, py::arg("merge_rise") = d.merge_rise,
        "granflow fssa's two collapses of runs of several box sizes: the joint (tau, d_f) fit of the size\n"
        "densities at one common MD threshold (threshold, or threshold_multiple x the largest noise) and the\n"
        "reference study's d_f from the CCDFs at per-run thresholds, with bootstrap intervals, per route.\n"
        "runs: dicts with box_length [2 R_S] and energy_drops' output (md), or route='aqs' and events (an\n"
        "AQS catalogue, its steady events: fssa keeps strain > steady_strain) and strain_start.\n"
        "dimension and mean_diameter (d_m, code lengths): the runs' common ones. Results in\n"
        "d_m units as fssa reports them; the options are fssa's flags (--bootstrap-blocks: bootstrap_blocks).");
}

}  // namespace granflow::python
