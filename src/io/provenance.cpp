#include "io/provenance.hpp"

#include <CLI/Version.hpp>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <hdf5.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "pair_kernel.hpp"

namespace granflow::io {

std::string code_version() { return std::string(GRANFLOW_VERSION) + " (" + GRANFLOW_GIT + ")"; }

std::vector<std::pair<std::string, std::string>> provenance(const std::string& command_line, int threads) {
  unsigned maj = 0, min = 0, rel = 0;
  H5get_libversion(&maj, &min, &rel);
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  const auto now = std::chrono::system_clock::now();
  return {
      {"code_version", code_version()},
      {"compiler", GRANFLOW_COMPILER},
      {"pair_kernel", kKernelPath},  // the SIMD path of this build: runs are bitwise equal per path
      {"hdf5", fmt::format("{}.{}.{}", maj, min, rel)},
      {"tomlplusplus", fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
      {"cli11", CLI11_VERSION},
      {"fmt", fmt::format("{}", FMT_VERSION)},
      {"nlohmann_json",
       fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
      {"openmp", fmt::format("{}", _OPENMP)},
      {"threads", fmt::format("{}", threads)},
      {"host", host},
      {"created", fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", fmt::gmtime(std::chrono::system_clock::to_time_t(now)))},
      {"command_line", command_line},
  };
}

}  // namespace granflow::io
