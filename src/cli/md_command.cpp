#include <fmt/format.h>

#include <memory>

#include "cli/commands.hpp"
#include "config/config.hpp"
#include "dynamics/md_run.hpp"

namespace granflow::cli {

void add_md_command(CLI::App& app, Action& action, const std::string& command_line) {
  auto opt = std::make_shared<DriverOptions>();
  opt->output = "granflow_md.h5";
  auto print_config = std::make_shared<bool>(false);
  opt->command_line = command_line;
  CLI::App* md = app.add_subcommand("md", "Sheared molecular dynamics with Lees-Edwards boundaries");
  md->add_option("-c,--config", opt->config_file, "TOML config file (keys: granflow md --print-config)");
  md->add_option("-o,--output", opt->output, "run file (HDF5/H5MD) to write")->capture_default_str();
  md->add_option("--set", opt->overrides, "override a config key: key=value (TOML value; strings quoted)")
      ->allow_extra_args(false);
  md->add_option("--threads", opt->threads, "OpenMP threads (default: all cores)");
  md->add_flag("--resume", opt->resume, "continue the run from its checkpoint (same config)");
  md->add_flag("--overwrite", opt->overwrite, "replace an existing run file, checkpoint and summary");
  md->add_option("--summary-json", opt->summary_json, "write the run summary as JSON to this file");
  md->add_flag("--quiet", opt->quiet, "no progress or log lines");
  md->add_flag("--print-config", *print_config, "print the full default config (with -c/--set: the resolved one) and exit");
  md->callback([&action, opt, print_config] {
    action = [opt, print_config] {
      if (*print_config) {
        fmt::print("{}", to_toml(load_config(opt->config_file, opt->overrides), true));
        return 0;
      }
      return run_md(*opt);
    };
  });
}

}  // namespace granflow::cli
