#include "run/driver_context.hpp"

#include "run/state_checks.hpp"

namespace granflow {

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
      config(load_config(o.config_file, o.overrides)),
      config_toml(to_toml(config, false)),
      checkpoint(checkpoint_path_for(o.output)) {}

void DriverContext::prepare_outputs() {
  resume_from = granflow::prepare_outputs(options, config);
  if (!resume_from) initial = load_initial_state(config);
}

void remove_stale_checkpoint(const DriverContext& ctx) {
  if (ctx.options.overwrite && fs::exists(ctx.checkpoint)) fs::remove(ctx.checkpoint);
}

}  // namespace granflow
