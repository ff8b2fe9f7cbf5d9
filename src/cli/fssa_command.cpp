// granflow fssa: the flags, their checks, the output files and the table
// around avalanche::run_fssa (avalanche/fssa_run.hpp).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <system_error>

#include "avalanche/fssa_checks.hpp"
#include "avalanche/fssa_run.hpp"
#include "cli/commands.hpp"
#include "config/config.hpp"
#include "io/atomic_write.hpp"
#include "io/io_error.hpp"

namespace granflow::cli {

namespace {

namespace av = granflow::avalanche;

struct FssaCliOptions {
  std::vector<std::filesystem::path> runs, analysis;
  std::filesystem::path output = "fssa.h5", summary_json;
  bool overwrite = false, quiet = false;
  av::LoadOptions load;
  av::FssaOptions fssa;
  double threshold = 0;  // --threshold, when given
  bool threshold_given = false;
  bool steady_given = false;
  std::string command_line;
};

void check_options(const FssaCliOptions& o) {
  av::FssaOptions fssa = o.fssa;
  if (o.threshold_given) fssa.threshold.absolute = o.threshold;
  av::check_fssa_options(o.load, fssa, o.steady_given);
  std::vector<io::NamedPath> inputs;
  for (const auto& p : o.runs) inputs.push_back({p, "an input"});
  for (const auto& p : o.analysis) inputs.push_back({p, "an --analysis input"});
  io::refuse_clashes({{o.output, "-o"}, {o.summary_json, "--summary-json"}}, inputs);
  std::error_code ec;
  if (!o.overwrite && std::filesystem::exists(o.output, ec))
    throw io::IoError(fmt::format("'{}' exists; pass --overwrite to replace it", o.output.string()));
  if (!o.summary_json.empty() && !o.overwrite && std::filesystem::exists(o.summary_json, ec))
    throw io::IoError(fmt::format("'{}' exists; pass --overwrite to replace it", o.summary_json.string()));
}

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  io::write_text_atomically(path, j.dump(2) + "\n");
}

int run_fssa(FssaCliOptions o) {
  check_options(o);
  av::FssaRequest q{o.runs, o.analysis, o.load, o.fssa, o.command_line};
  if (o.threshold_given) q.fssa.threshold.absolute = o.threshold;
  q.fssa.merge_rise = o.load.merge_rise;
  const av::FssaOutcome out = av::run_fssa(q);
  av::write_fssa_file(o.output, out.report, o.overwrite);
  if (!o.summary_json.empty()) write_json(o.summary_json, av::fssa_summary(out.report));
  for (const auto& n : out.notes) fmt::print(stderr, "granflow fssa: note: {}\n", n);
  if (!o.quiet) {
    fmt::print("{}", av::fssa_table(out.report));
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
  cmd->add_option("--threshold", opt->threshold,
                  "MD: the one energy-drop threshold of the joint fit, for every run, code units k_s (2 R_S)^2 "
                  "(default: --threshold-multiple x the largest steady median |dU|)");
  cmd->add_option("--threshold-multiple", opt->fssa.threshold.multiple,
                  "MD: the joint fit's common threshold in units of the largest run's steady median |dU|")
      ->capture_default_str();
  cmd->add_option("--relative-threshold", opt->load.relative_threshold,
                  "MD: each run's own threshold for the seed's CCDF collapse, in units of its median |dU|")
      ->capture_default_str();
  cmd->add_option("--merge-rise", opt->load.merge_rise,
                  "MD: join decreasing runs across rises below this x the run's median |dU| (0: off)")
      ->capture_default_str();
  cmd->add_option("--scan", opt->fssa.threshold.scan,
                  "MD: threshold scan, multiples of the largest steady median |dU| (comma-separated)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--steady-strain", opt->load.steady_strain,
                  "only events at strain above this count (default: each run's output.steady_strain)");
  cmd->add_option("--bootstrap", opt->fssa.bootstrap, "bootstrap refits (runs, then strain blocks within runs)")
      ->capture_default_str();
  cmd->add_option("--bootstrap-blocks", opt->fssa.blocks, "blocks of equal strain per run's steady window")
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
  cmd->callback([&action, opt, cmd] {
    opt->threshold_given = cmd->count("--threshold") > 0;
    opt->steady_given = cmd->count("--steady-strain") > 0;
    action = [opt] { return run_fssa(*opt); };
  });
}

}  // namespace granflow::cli
