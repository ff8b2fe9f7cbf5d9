// granflow report: checks the inputs (they exist, are HDF5 and of a known
// kind), then runs the matplotlib script scripts/report/report.py, which
// reads them and writes DIR/index.html with its figures beside it.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <system_error>

#include "cli/child_process.hpp"
#include "cli/commands.hpp"
#include "config/config.hpp"
#include "io/atomic_write.hpp"
#include "io/h5.hpp"
#include "io/io_error.hpp"

#ifndef GRANFLOW_REPORT_SCRIPT_DEFAULT
#error "GRANFLOW_REPORT_SCRIPT_DEFAULT (the path of scripts/report/report.py) must be defined by the build"
#endif

namespace granflow::cli {

namespace {

struct ReportOptions {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path output;
  bool overwrite = false, quiet = false;
};

// The kind of a granflow output: "md", "aqs" (run files), "analysis", "fssa".
std::string input_kind(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw io::IoError(fmt::format("input '{}' is a directory, not an HDF5 file", path.string()));
  const io::h5::File file = io::h5::open_file(path, false);  // names missing and non-HDF5 files
  if (io::h5::exists(file, "/fssa")) return "fssa";
  if (io::h5::exists(file, "/analysis")) return "analysis";
  if (io::h5::exists(file, "/granflow/provenance")) {
    const io::h5::Group prov = io::h5::open_group(file, "/granflow/provenance");
    if (io::h5::has_attribute(prov, "mode")) {
      const auto mode = io::h5::read_attribute<std::string>(prov, "mode");
      if (mode == "md" && io::h5::exists(file, "/granflow/series")) return "md";
      if (mode == "aqs" && io::h5::exists(file, "/granflow/aqs")) return "aqs";
      throw io::IoError(
          fmt::format("input '{}' is a granflow file of mode '{}' without its {} table (a checkpoint or an "
                      "unfinished file?)",
                      path.string(), mode, mode == "md" ? "series" : "aqs"));
    }
  }
  throw io::IoError(
      fmt::format("input '{}' is HDF5 but of no known kind: expected an md or aqs run file, a granflow "
                  "analyze output or a granflow fssa output",
                  path.string()));
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

int run_report(const ReportOptions& o) {
  std::vector<std::string> argv;
  const std::string python = env_or("GRANFLOW_PYTHON", "/usr/bin/python3");
  const std::string script = env_or("GRANFLOW_REPORT_SCRIPT", GRANFLOW_REPORT_SCRIPT_DEFAULT);
  std::error_code ec;
  if (o.output.empty()) throw ConfigError("-o DIR is required");
  if (std::filesystem::exists(o.output, ec) && !std::filesystem::is_directory(o.output, ec))
    throw io::IoError(fmt::format("output '{}' exists and is not a directory", o.output.string()));
  const std::filesystem::path index = o.output / "index.html";
  if (!o.overwrite && std::filesystem::exists(index, ec))
    throw io::IoError(fmt::format("'{}' exists; pass --overwrite to replace the report", index.string()));
  // The page and its PNG figures replace what is there: never an input.
  for (const auto& p : o.inputs) {
    const std::string ext = p.extension().string();
    if (p.filename() == "index.html" || ext == ".png")
      io::refuse_clashes({{o.output / p.filename(), "the report's page or figure"}}, {{p, "an input"}});
  }
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const auto& p : o.inputs) inputs.emplace_back(input_kind(p), p.string());
  if (access(python.c_str(), X_OK) != 0)
    throw io::IoError(
        fmt::format("python '{}' is not an executable (set GRANFLOW_PYTHON, or install python3 "
                    "python3-matplotlib python3-h5py)",
                    python));
  if (!std::filesystem::is_regular_file(script, ec))
    throw io::IoError(
        fmt::format("report script '{}' not found (set GRANFLOW_REPORT_SCRIPT to scripts/report/report.py)", script));
  argv = {python, script, "--output", o.output.string()};
  if (o.overwrite) argv.push_back("--overwrite");
  if (o.quiet) argv.push_back("--quiet");
  for (const auto& [kind, path] : inputs) {
    argv.push_back("--input");
    argv.push_back(kind);
    argv.push_back(path);
  }
  // The script prints its own one-line errors; its exit code is ours.
  const ChildResult r = run_child(argv);
  if (r.signalled) throw io::IoError(fmt::format("the report script '{}' was killed by signal {}", script, r.signal));
  return r.exit_code;
}

}  // namespace

void add_report_command(CLI::App& app, Action& action) {
  auto opt = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report", "HTML report with matplotlib figures from md/aqs run files, analyze and fssa outputs");
  cmd->add_option("inputs", opt->inputs, "granflow outputs (.h5): md/aqs run files, analyze outputs, fssa outputs")
      ->required();
  cmd->add_option("-o,--output", opt->output, "report directory (index.html and the PNG figures)")->required();
  cmd->add_flag("--overwrite", opt->overwrite, "replace an existing DIR/index.html and its figures");
  cmd->add_flag("--quiet", opt->quiet, "print nothing on success");
  cmd->callback([opt, &action] { action = [opt] { return run_report(*opt); }; });
}

}  // namespace granflow::cli
