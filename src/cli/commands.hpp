// Each granflow mode registers its sub-command on the shared CLI11 app.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace granflow::cli {

// The action a parsed sub-command runs; returns the exit code.
using Action = std::function<int()>;

void add_md_command(CLI::App& app, Action& action, const std::string& command_line);
void add_aqs_command(CLI::App& app, Action& action, const std::string& command_line);
void add_export_command(CLI::App& app, Action& action);
void add_analyze_command(CLI::App& app, Action& action, const std::string& command_line);
void add_fssa_command(CLI::App& app, Action& action, const std::string& command_line);
void add_report_command(CLI::App& app, Action& action);
void add_import_command(CLI::App& app, Action& action, const std::string& command_line);

}  // namespace granflow::cli
