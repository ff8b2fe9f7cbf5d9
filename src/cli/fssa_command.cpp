// granflow fssa: avalanche statistics and finite-size scaling of many runs.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <system_error>

#include "avalanche/fssa.hpp"
#include "avalanche/fssa_output.hpp"
#include "avalanche/measured_spectrum.hpp"
#include "avalanche/run_events.hpp"
#include "cli/commands.hpp"
#include "config/config.hpp"
#include "io/io_error.hpp"
#include "io/provenance.hpp"

namespace granflow::cli {

namespace {

namespace av = granflow::avalanche;

struct FssaCliOptions {
  std::vector<std::filesystem::path> runs, analysis;
  std::filesystem::path output = "fssa.h5", summary_json;
  bool overwrite = false, quiet = false;
  av::LoadOptions load;
  av::FssaOptions fssa;
  std::string command_line;
};

void check_options(const FssaCliOptions& o) {
  if (o.fssa.bootstrap < 1) throw ConfigError(fmt::format("--bootstrap {} must be >= 1", o.fssa.bootstrap));
  if (!(o.fssa.confidence > 0 && o.fssa.confidence < 1))
    throw ConfigError(fmt::format("--confidence {} must be in (0, 1)", o.fssa.confidence));
  if (!(o.load.threshold.absolute >= 0))
    throw ConfigError(fmt::format("--threshold {} must be >= 0", o.load.threshold.absolute));
  if (!(o.load.threshold.relative >= 0))
    throw ConfigError(fmt::format("--relative-threshold {} must be >= 0", o.load.threshold.relative));
  if (o.fssa.fit.bins_per_decade < 1)
    throw ConfigError(fmt::format("--bins-per-decade {} must be >= 1", o.fssa.fit.bins_per_decade));
  std::error_code ec;
  if (!o.overwrite && std::filesystem::exists(o.output, ec))
    throw IoError(fmt::format("'{}' exists; pass --overwrite to replace it", o.output.string()));
  if (!o.summary_json.empty() && !o.overwrite && std::filesystem::exists(o.summary_json, ec))
    throw IoError(fmt::format("'{}' exists; pass --overwrite to replace it", o.summary_json.string()));
}

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw IoError(fmt::format("cannot create '{}'", path.string()));
    out << j.dump(2) << '\n';
    if (!out) throw IoError(fmt::format("cannot write '{}'", path.string()));
  }
  std::filesystem::rename(tmp, path);
}

int run_fssa(const FssaCliOptions& o) {
  check_options(o);
  std::vector<av::RunEvents> runs;
  for (const auto& path : o.runs) runs.push_back(av::load_run_events(path, o.load));
  std::vector<av::MeasuredSpectrum> measured;
  for (const auto& path : o.analysis) measured.push_back(av::read_measured_spectrum(path));

  av::FssaReport report;
  report.options = o.fssa;
  report.load = o.load;
  report.run_files = o.runs;
  report.analysis_files = o.analysis;
  report.measured = measured;
  report.provenance = provenance(o.command_line, 1);
  std::vector<std::string> notes;
  for (const auto& r : runs)
    if (r.events.size() == 0)
      notes.push_back(fmt::format("'{}' has no {} events in the steady state (strain > {})", r.path.string(),
                                  r.route, o.load.steady_strain));
  auto by_route = av::split_by_route(std::move(runs));
  auto events_of = [](const std::vector<av::RunEvents>& rr) {
    std::size_t n = 0;
    for (const auto& r : rr) n += r.events.size();
    return n;
  };
  const bool some_events = std::any_of(by_route.begin(), by_route.end(), [&](const auto& rr) { return events_of(rr) > 0; });
  for (auto& route_runs : by_route) {
    // A route without any event is left out when another route has events
    // (e.g. AQS below jamming); with no events at all analyse_route says so.
    if (some_events && events_of(route_runs) == 0) {
      notes.push_back(fmt::format("{}: no events in any run; the route is left out", route_runs.front().route));
      continue;
    }
    report.routes.push_back(av::analyse_route(std::move(route_runs), o.fssa));
  }
  for (const auto& r : report.routes)
    if (!r.fit) notes.push_back(fmt::format("{}: {}; the CCDFs are still written", r.route, r.fit_message));

  av::write_fssa_file(o.output, report, o.overwrite);
  if (!o.summary_json.empty()) write_json(o.summary_json, av::fssa_summary(report));
  for (const auto& n : notes) fmt::print(stderr, "granflow fssa: note: {}\n", n);
  if (!o.quiet) {
    fmt::print("{}", av::fssa_table(report));
    fmt::print("wrote '{}'{}\n", o.output.string(),
               o.summary_json.empty() ? "" : fmt::format(" and '{}'", o.summary_json.string()));
  }
  return 0;
}

}  // namespace

void add_fssa_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto opt = std::make_shared<FssaCliOptions>();
  opt->command_line = command_line;
  CLI::App* cmd = app.add_subcommand("fssa", "Avalanche statistics and finite-size scaling (MD and AQS runs)");
  cmd->add_option("run_files", opt->runs, "granflow run files (.h5), md and/or aqs, several sizes")->required();
  cmd->add_option("-o,--output", opt->output, "fssa output file (HDF5)")->capture_default_str();
  cmd->add_option("--summary-json", opt->summary_json, "write the fitted numbers as JSON to this file");
  cmd->add_option("--analysis", opt->analysis, "granflow analyze outputs: the measured E(k) exponent");
  cmd->add_flag("--overwrite", opt->overwrite, "replace an existing output and summary");
  cmd->add_option("--threshold", opt->load.threshold.absolute,
                  "MD: smallest energy drop counted, code units k_s (2 R_S)^2")
      ->capture_default_str();
  cmd->add_option("--relative-threshold", opt->load.threshold.relative,
                  "MD: smallest drop counted in units of the median |dU| between samples "
                  "(the larger of the two thresholds applies)")
      ->capture_default_str();
  cmd->add_option("--steady-strain", opt->load.steady_strain, "only events at strain above this count")
      ->capture_default_str();
  cmd->add_option("--bootstrap", opt->fssa.bootstrap, "bootstrap refits (runs, then events within runs)")
      ->capture_default_str();
  cmd->add_option("--seed", opt->fssa.seed, "seed of the bootstrap")->capture_default_str();
  cmd->add_option("--confidence", opt->fssa.confidence, "level of the bootstrap intervals")->capture_default_str();
  cmd->add_option("--bins-per-decade", opt->fssa.fit.bins_per_decade, "log bins of Delta E for the fit")
      ->capture_default_str();
  cmd->add_option("--min-bin-count", opt->fssa.fit.min_count, "bins with fewer events are not fitted")
      ->capture_default_str();
  cmd->add_option("--fit-min-size", opt->fssa.fit.fit_min_size,
                  "bins below this Delta E [k_s d_m^2] are not fitted (lower cutoff)")
      ->capture_default_str();
  cmd->add_flag("--quiet", opt->quiet, "no table on stdout");
  cmd->callback([&action, opt] { action = [opt] { return run_fssa(*opt); }; });
}

}  // namespace granflow::cli
