// Code and dependency versions recorded in every run file.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace granflow::io {

std::string code_version();

// name -> value pairs: code version, compiler, pair-kernel path, dependency versions, host,
// time, thread count and the command line.
std::vector<std::pair<std::string, std::string>> provenance(const std::string& command_line, int threads);

}  // namespace granflow::io
