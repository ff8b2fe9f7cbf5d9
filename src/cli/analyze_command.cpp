// granflow analyze: the flags (numeric ones from the options registry,
// analysis/options.hpp), --only parsed into Parts once, the progress line
// and the printed table around analysis::run_analyze.
#include <fmt/format.h>
#include <omp.h>

#include <memory>
#include <variant>

#include "analysis/driver.hpp"
#include "cli/analyze_table.hpp"
#include "cli/commands.hpp"
#include "config/config.hpp"

namespace granflow::cli {

namespace {

struct AnalyzeCli {
  analysis::AnalyzeRequest request;
  std::string only;  // comma-separated parts; empty: all
  int threads = 0;   // 0: all cores
  bool quiet = false;
};

analysis::Parts parse_parts(const std::string& list) {
  analysis::Parts parts;
  std::size_t at = 0;
  while (at <= list.size()) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    const std::string name = list.substr(at, comma - at);
    const auto part = analysis::part_named(name);
    if (!part)
      throw ConfigError(
          fmt::format("--only: unknown part '{}'; parts are pdf, spectrum, correlation, vorticity, clusters", name));
    parts.insert(*part);
    at = comma + 1;
  }
  return parts;
}

int run(AnalyzeCli c) {
  analysis::AnalyzeRequest& q = c.request;
  if (!c.only.empty()) q.options.parts = parse_parts(c.only);
  if (q.options.from_strain > q.options.to_strain)
    throw ConfigError(
        fmt::format("--from-strain {:g} is above --to-strain {:g}", q.options.from_strain, q.options.to_strain));
  if (c.threads < 0) throw ConfigError("--threads must be >= 1");
  if (c.threads > 0) omp_set_num_threads(c.threads);
  SnapshotProgressLine line(c.quiet);
  const analysis::AnalyzeOutcome out = analysis::run_analyze(
      q, [&](std::size_t done, std::size_t total, const std::string& where) { line.update(done, total, where); });
  print_analysis_table(out.pipeline, out.seconds);
  fmt::print("wrote '{}'\n", out.output.string());
  return 0;
}

}  // namespace

void add_analyze_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto c = std::make_shared<AnalyzeCli>();
  analysis::AnalyzeRequest& q = c->request;
  q.command_line = command_line;
  auto& o = q.options;
  CLI::App* cmd = app.add_subcommand("analyze", "Spectrum, correlations, vorticity and clusters of run files");
  cmd->add_option("run_files", q.inputs, "granflow run files (MD or AQS); several pool into one result")->required();
  cmd->add_option("-o,--output", q.output, "analysis file to write (default: RUN.analysis.h5 next to the first input)");
  cmd->add_option("--from-strain", o.from_strain, "first strain analysed");
  cmd->add_option("--to-strain", o.to_strain, "last strain analysed");
  cmd->add_option("--only", c->only, "comma-separated parts: pdf,spectrum,correlation,vorticity,clusters");
  cmd->add_flag("--keep-fields", o.keep_fields, "store per-snapshot coarse-grained fields and cluster labels");
  cmd->add_option("--threads", c->threads, "OpenMP and FFTW threads (default: all cores)");
  cmd->add_option("--summary-json", q.summary_json, "write the fitted numbers and timings as JSON");
  cmd->add_flag("--overwrite", q.overwrite, "replace an existing output / summary");
  cmd->add_flag("--quiet", c->quiet, "no progress lines");
  cmd->add_flag("--direct-spectrum", o.direct_spectrum, "use the direct sum over particles (slow reference)");
  for (const analysis::NumericOption& opt : analysis::numeric_options()) {
    CLI::Option* added =
        std::visit([&](auto member) { return cmd->add_option(opt.flag, o.*member, opt.help); }, opt.member);
    if (opt.show_default) added->capture_default_str();
  }
  cmd->callback([&action, c, cmd] {
    for (const analysis::NumericOption& opt : analysis::numeric_options())
      if (opt.scaling != analysis::Scaling::none && cmd->count(opt.flag) > 0) c->request.lengths_given.insert(opt.flag);
    action = [c] { return run(*c); };
  });
}

}  // namespace granflow::cli
