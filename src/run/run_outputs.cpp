#include "run/run_outputs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <algorithm>
#include <fstream>

#include "io/checkpoint.hpp"
#include "io/io_error.hpp"
#include "io/provenance.hpp"

namespace granflow::run {

namespace fs = std::filesystem;

fs::path checkpoint_path_for(const fs::path& output) {
  fs::path p = output;
  p.replace_extension();
  return p.string() + ".checkpoint.h5";
}

void apply_thread_option(const DriverOptions& o) {
  if (o.threads < 0) throw ConfigError(fmt::format("--threads {}: must be >= 1", o.threads));
  if (o.resume && o.overwrite) throw ConfigError("--resume and --overwrite exclude each other");
  if (o.threads > 0) omp_set_num_threads(o.threads);
}

namespace {

void require_folder(const fs::path& file, const char* what) {
  const fs::path parent = fs::absolute(file).parent_path();
  if (!fs::is_directory(parent))
    throw io::IoError(
        fmt::format("cannot create {} '{}': directory '{}' does not exist", what, file.string(), parent.string()));
}

// No output may be another output or the input, whatever --overwrite says:
// that would destroy the user's data.
void refuse_clashing_outputs(const DriverOptions& o, const Config& config, const fs::path& checkpoint) {
  if (o.output.empty() || o.output.filename().empty())
    throw ConfigError(fmt::format("-o '{}': give the run file's name", o.output.string()));
  const fs::path initial = config.system.random_start() ? fs::path() : fs::path(config.system.initial);
  std::vector<io::NamedPath> inputs;
  if (!initial.empty())
    inputs = {{initial, "system.initial"}, {checkpoint_path_for(initial), "the checkpoint of system.initial"}};
  refuse_clashes({{o.output, "-o"}, {checkpoint, "the checkpoint"}, {o.summary_json, "--summary-json"}}, inputs);
}

}  // namespace

std::optional<io::Checkpoint> prepare_outputs(const DriverOptions& o, const Config& config,
                                              const std::vector<std::string>& ignored) {
  const fs::path checkpoint = checkpoint_path_for(o.output);
  refuse_clashing_outputs(o, config, checkpoint);
  require_folder(o.output, "the run file");
  if (!o.summary_json.empty()) require_folder(o.summary_json, "the summary");
  if (o.resume) {
    if (!fs::exists(checkpoint))
      throw io::IoError(
          fmt::format("--resume: no checkpoint '{}' next to '{}'", checkpoint.string(), o.output.string()));
    if (!fs::exists(o.output))
      throw io::IoError(fmt::format("--resume: run file '{}' is missing (its checkpoint exists)", o.output.string()));
    io::Checkpoint c = io::read_checkpoint(checkpoint);
    std::vector<std::string> renamed;
    const Config stored = config_from_toml(c.config_toml, checkpoint.string(), &renamed);
    if (!renamed.empty())
      log_line(o, fmt::format("note: '{}' was written before keys were renamed ({}); read under the new names",
                              checkpoint.string(), fmt::join(renamed, ", ")));
    std::vector<std::string> diff;
    for (auto& k : differing_keys(stored, config))
      if (std::find(ignored.begin(), ignored.end(), k) == ignored.end()) diff.push_back(k);
    if (!diff.empty())
      throw ConfigError(
          fmt::format("--resume: '{}' was made by another config (differs in {}); use its config or a new -o",
                      o.output.string(), fmt::join(diff, ", ")));
    return c;
  }
  if (o.overwrite) return std::nullopt;
  for (const fs::path& p : {o.output, checkpoint, o.summary_json})
    if (!p.empty() && fs::exists(p))
      throw io::IoError(
          fmt::format("'{}' exists; pass --overwrite to replace it or --resume to continue the run", p.string()));
  return std::nullopt;
}

io::ResumeRecord resume_record(const DriverOptions& o) {
  io::ResumeRecord r;
  r.command_line = o.command_line;
  r.threads = omp_get_max_threads();
  for (const auto& [name, value] : io::provenance(o.command_line, r.threads))
    if (name == "created") r.time = value;
  return r;
}

void log_line(const DriverOptions& o, const std::string& text) {
  if (!o.quiet) fmt::print(stderr, "{}\n", text);
}

}  // namespace granflow::run
