// granflow: one binary, one sub-command per mode. Errors at the boundary
// become one line on stderr and a non-zero exit code.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>

#include "cli/commands.hpp"
#include "config/config.hpp"
#include "errors.hpp"
#include "io/io_error.hpp"
#include "io/provenance.hpp"

int main(int argc, char** argv) {
  // Blocks of 128 KB and more are mapped on their own and unmapped when
  // freed. glibc otherwise raises this threshold to the size of each such
  // block freed, after which the large temporaries of a run (output, list
  // builds) come from the heap and stay resident as holes: 1.2 MB more
  // peak RSS at N = 65536 (bench/RESULTS.md).
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  CLI::App app{"granflow: sheared dense granular matter by MD and AQS"};
  app.set_version_flag("--version", granflow::io::code_version());
  app.require_subcommand(1);
  // One line per parse error (CLI11 adds a "Run with --help" line by default).
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return "granflow: " + std::string(e.what()) + "\n"; });
  granflow::cli::Action action;
  granflow::cli::add_md_command(app, action, command_line);
  granflow::cli::add_aqs_command(app, action, command_line);
  granflow::cli::add_export_command(app, action);
  granflow::cli::add_analyze_command(app, action, command_line);
  granflow::cli::add_fssa_command(app, action, command_line);
  granflow::cli::add_report_command(app, action);
  granflow::cli::add_import_command(app, action, command_line);
  std::vector<std::string> modes;
  for (const CLI::App* sub : app.get_subcommands({})) modes.push_back(sub->get_name());
  if (argc > 1 && argv[1][0] != '-' && std::find(modes.begin(), modes.end(), argv[1]) == modes.end()) {
    fmt::print(stderr, "granflow: unknown mode '{}'; modes are {}\n", argv[1], fmt::join(modes, ", "));
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print and succeed; every other parse error is bad
    // usage, exit code 2 like a config error (CLI11's own codes are its
    // internals: "Could not convert" is 104).
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  const std::string mode = app.get_subcommands().front()->get_name();
  try {
    return action();
  } catch (const granflow::ConfigError& e) {
    fmt::print(stderr, "granflow {}: config error: {}\n", mode, e.what());
    return 2;
  } catch (const granflow::io::IoError& e) {
    fmt::print(stderr, "granflow {}: file error: {}\n", mode, e.what());
    return 3;
  } catch (const granflow::NonFiniteError& e) {
    fmt::print(stderr, "granflow {}: {}\n", mode, e.what());
    return 4;
  } catch (const granflow::MinimisationError& e) {
    fmt::print(stderr, "granflow {}: {}\n", mode, e.what());
    return 5;
  } catch (const std::exception& e) {
    fmt::print(stderr, "granflow {}: error: {}\n", mode, e.what());
    return 1;
  }
}
