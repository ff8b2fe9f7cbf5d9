#include "run/driver_context.hpp"

#include "run/state_checks.hpp"
#include "run/state_file_config.hpp"

namespace granflow::run {

namespace fs = std::filesystem;

namespace {

// Checked before anything else is read, so a bad flag is named first.
const DriverOptions& with_thread_option(const DriverOptions& options) {
  apply_thread_option(options);
  return options;
}

}  // namespace

DriverContext::DriverContext(const DriverOptions& o)
    : options(with_thread_option(o)),
      config(load_config(o.config_file, o.overrides, &given)),
      config_toml(to_toml(config, false)),
      checkpoint(checkpoint_path_for(o.output)) {}

void DriverContext::prepare_outputs() {
  const bool from_file = !config.system.random_start();
  std::vector<std::string> may_differ{"output.checkpoint_every"};
  if (from_file)  // on resume, the state keys left unset are the stored run's
    for (const char* key : kStateFileKeys)
      if (!given.count(key)) may_differ.emplace_back(key);
  resume_from = run::prepare_outputs(options, config, may_differ);
  if (!resume_from)
    initial = load_initial_state(config, given);
  else if (from_file)
    adopt_stored_state_keys(config, given, config_from_toml(resume_from->config_toml, checkpoint.string()));
  config_toml = to_toml(config, false);
}

void remove_stale_checkpoint(const DriverContext& ctx) {
  if (ctx.options.overwrite && fs::exists(ctx.checkpoint)) fs::remove(ctx.checkpoint);
}

}  // namespace granflow::run
