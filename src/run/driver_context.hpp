// What every driver (md, aqs) starts from: its options, the resolved config
// and its TOML, the checkpoint path, and either the checkpoint to resume
// from or the initial state of a fresh run. Also opens the run file.
#pragma once
#include <filesystem>
#include <optional>
#include <set>
#include <string>

#include "config/config.hpp"
#include "io/records.hpp"
#include "io/run_file.hpp"
#include "run/driver_options.hpp"
#include "run/run_outputs.hpp"

namespace granflow::run {

struct DriverContext {
  const DriverOptions& options;
  std::set<std::string> given;  // the config keys the user set (file or --set)
  Config config;
  std::string config_toml;
  std::filesystem::path checkpoint;
  std::optional<io::Checkpoint> resume_from;  // with --resume
  std::optional<io::InitialState> initial;    // a fresh run from a file

  // Checks the thread option and loads the config (ConfigError on bad input).
  explicit DriverContext(const DriverOptions& options);

  // Refuses clashing or existing outputs and a resume of another config;
  // then reads the checkpoint (--resume) or the initial state (a fresh run).
  // A start from a file decides the state keys the user left unset
  // (run/state_file_config.hpp); config_toml is then remade.
  void prepare_outputs();
};

// With --overwrite, the checkpoint of the run being replaced.
void remove_stale_checkpoint(const DriverContext& ctx);

// The run file: reopened on --resume; else created from make_header() and
// a stale checkpoint of an overwritten run removed.
template <class MakeHeader>
io::RunFileWriter open_run_file(const DriverContext& ctx, MakeHeader make_header) {
  if (ctx.resume_from)
    return io::RunFileWriter::reopen(ctx.options.output, *ctx.resume_from, resume_record(ctx.options));
  io::RunFileWriter writer = io::RunFileWriter::create(ctx.options.output, make_header(), ctx.options.overwrite);
  remove_stale_checkpoint(ctx);
  return writer;
}

}  // namespace granflow::run
