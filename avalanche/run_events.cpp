#include "avalanche/run_events.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "config/config.hpp"
#include "io/h5.hpp"
#include "io/run_file.hpp"

namespace granflow::avalanche {
namespace {

EnergySeries md_series(const std::filesystem::path& path) {
  const io::RunFileReader reader(path);
  EnergySeries s;
  for (const io::Sample& sample : reader.samples()) {
    // What the drop detection assumes: finite energies and strains.
    if (!std::isfinite(sample.observables.potential_energy) || !std::isfinite(sample.strain))
      throw io::IoError(fmt::format("'{}': /granflow/series at step {} has a non-finite potential_energy or strain",
                                    path.string(), sample.step));
    s.step.push_back(sample.step);
    s.time.push_back(sample.time);
    s.strain.push_back(sample.strain);
    s.potential_energy.push_back(sample.observables.potential_energy);
    s.shear_stress.push_back(sample.observables.shear_stress);
  }
  return s;
}

// AQS events are drops: finite and positive energy drops at finite strains.
EventCatalogue checked_drops(EventCatalogue c, const std::string& name) {
  for (std::size_t i = 0; i < c.size(); ++i)
    if (!(std::isfinite(c.energy_drop[i]) && c.energy_drop[i] > 0) || !std::isfinite(c.strain[i]))
      throw io::IoError(
          fmt::format("'{}': /granflow/events row {} has energy_drop {} at strain {}; drops must be positive "
                      "and finite",
                      name, i, c.energy_drop[i], c.strain[i]));
  return c;
}

// d_m = R_S + R_L, the report's length unit (units.hpp).
double mean_diameter(const std::vector<double>& radius, const std::string& name) {
  if (radius.empty()) throw io::IoError(fmt::format("'{}': /particles/all/radius is empty", name));
  const auto [small, large] = std::minmax_element(radius.begin(), radius.end());
  if (!(std::isfinite(*large) && *small > 0))
    throw io::IoError(fmt::format("'{}': /particles/all/radius must hold positive finite radii (found {:g} to {:g})",
                                  name, *small, *large));
  return *small + *large;
}

}  // namespace

EventCatalogue steady_events(const EventCatalogue& all, double steady_strain) {
  EventCatalogue kept;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all.strain[i] > steady_strain) kept.push_from(all, i);
  return kept;
}

EventCatalogue drops_above(const EventCatalogue& all, double cut) {
  EventCatalogue kept;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all.energy_drop[i] > cut) kept.push_from(all, i);
  return kept;
}

void detect_md_events(RunEvents& run, const EnergySeries& series, const LoadOptions& options) {
  run.strain_start = options.steady_strain;
  if (!series.strain.empty()) run.strain_end = series.strain.back();
  run.noise = steady_noise(series, options.steady_strain);
  run.own_threshold = options.relative_threshold * run.noise;
  run.threshold = run.own_threshold;
  run.drops = steady_events(find_drops(series, 0.0, options.merge_rise * run.noise), options.steady_strain);
  if (options.merge_rise > 0) run.drops_unmerged = steady_events(find_drops(series, 0.0), options.steady_strain);
  run.events = drops_above(run.drops, run.threshold);
}

RunEvents load_run_events(const std::filesystem::path& path, const LoadOptions& given) {
  const std::string name = path.string();
  RunEvents run;
  run.path = path;
  LoadOptions options = given;
  {
    const io::h5::File file = io::h5::open_file(path, /*writable=*/false);
    for (const char* required : {"/granflow/provenance", "/particles/all/box", "/particles/all/radius"})
      if (!io::h5::exists(file, required))
        throw io::IoError(fmt::format("'{}' has no {}: not a granflow run file", name, required));
    if (std::isnan(options.steady_strain)) {  // the run's own; a file without a stored config: the default
      const io::h5::Group provenance = io::h5::open_group(file, "/granflow/provenance");
      options.steady_strain =
          io::h5::exists(provenance, "config")
              ? config_from_toml(io::h5::read_string_dataset(provenance, "config"), name + " (its stored config)")
                    .output.steady_strain
              : Config{}.output.steady_strain;
    }
    run.strain_start = options.steady_strain;
    run.route = io::h5::read_attribute<std::string>(io::h5::open_group(file, "/granflow/provenance"), "mode");
    run.dimension = io::h5::read_attribute<int>(io::h5::open_group(file, "/particles/all/box"), "dimension");
    run.box_length = io::h5::read_attribute<double>(io::h5::open_group(file, "/granflow"), "box_length");
    run.particles = static_cast<std::int64_t>(io::h5::rows(io::h5::open_dataset(file, "/particles/all/radius")));
    run.mean_diameter = mean_diameter(io::h5::read_all<double>(file, "/particles/all/radius"), name);
    if (run.dimension != 2 && run.dimension != 3)
      throw io::IoError(fmt::format("'{}': box dimension is {}, must be 2 or 3", name, run.dimension));
    if (!(std::isfinite(run.box_length) && run.box_length > 0))
      throw io::IoError(fmt::format("'{}': box_length {} is not positive", name, run.box_length));
    if (run.route == "aqs") {
      // The AQS writer creates /granflow/events with its first event: a run
      // file with its per-step table and no events table has no events.
      if (io::h5::exists(file, "/granflow/events"))
        run.events =
            steady_events(checked_drops(read_catalogue(file, "/granflow/events"), name), options.steady_strain);
      else if (!io::h5::exists(file, "/granflow/aqs"))
        throw io::IoError(fmt::format("'{}' is an AQS run file without /granflow/events and /granflow/aqs", name));
      run.drops = run.events;
      for (double s : run.events.strain) run.strain_end = std::max(run.strain_end, s);
      if (io::h5::exists(file, "/granflow/aqs/strain"))
        for (double s : io::h5::read_all<double>(file, "/granflow/aqs/strain"))
          run.strain_end = std::max(run.strain_end, s);
      return run;
    }
    if (run.route != "md")
      throw io::IoError(
          fmt::format("'{}': mode '{}' has no events (fssa reads md and aqs run files)", name, run.route));
  }
  const EnergySeries series = md_series(path);
  try {
    detect_md_events(run, series, options);
  } catch (const std::invalid_argument& e) {
    throw io::IoError(fmt::format("'{}': {}", name, e.what()));
  }
  return run;
}

}  // namespace granflow::avalanche
