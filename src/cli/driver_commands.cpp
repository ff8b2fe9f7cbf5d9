// The two drivers' sub-commands, md and aqs: one option set, one behaviour.
#include <fmt/format.h>

#include <memory>

#include "cli/commands.hpp"
#include "config/config.hpp"
#include "dynamics/md_run.hpp"
#include "minimisation/aqs/aqs_run.hpp"

namespace granflow::cli {
namespace {

void add_driver_command(CLI::App& app, Action& action, const std::string& command_line, const std::string& name,
                        const std::string& description, int (*run_driver)(const run::DriverOptions&)) {
  auto opt = std::make_shared<run::DriverOptions>();
  auto print_config = std::make_shared<bool>(false);
  opt->command_line = command_line;
  opt->output = "granflow_" + name + ".h5";
  CLI::App* sub = app.add_subcommand(name, description);
  sub->add_option("-c,--config", opt->config_file,
                  fmt::format("TOML config file (keys: granflow {} --print-config)", name));
  sub->add_option("-o,--output", opt->output, "run file (HDF5/H5MD) to write")->capture_default_str();
  sub->add_option("--set", opt->overrides, "override a config key: key=value (TOML value; strings quoted)")
      ->allow_extra_args(false);
  sub->add_option("--threads", opt->threads, "OpenMP threads (default: all cores)");
  sub->add_flag("--resume", opt->resume, "continue the run from its checkpoint (same config)");
  sub->add_flag("--overwrite", opt->overwrite, "replace an existing run file, checkpoint and summary");
  sub->add_option("--summary-json", opt->summary_json, "write the run summary as JSON to this file");
  sub->add_flag("--quiet", opt->quiet, "no progress or log lines");
  sub->add_flag("--print-config", *print_config,
                "print the full default config (with -c/--set: the resolved one) and exit");
  sub->callback([&action, opt, print_config, run_driver] {
    action = [opt, print_config, run_driver] {
      if (*print_config) {
        fmt::print("{}", to_toml(load_config(opt->config_file, opt->overrides), true));
        return 0;
      }
      return run_driver(*opt);
    };
  });
}

}  // namespace

void add_md_command(CLI::App& app, Action& action, const std::string& command_line) {
  add_driver_command(app, action, command_line, "md", "Sheared molecular dynamics with Lees-Edwards boundaries",
                     dynamics::run_md);
}

void add_aqs_command(CLI::App& app, Action& action, const std::string& command_line) {
  add_driver_command(app, action, command_line, "aqs",
                     "Athermal quasistatic shear: affine strain steps, each followed by energy minimisation",
                     aqs::run_aqs);
}

}  // namespace granflow::cli
