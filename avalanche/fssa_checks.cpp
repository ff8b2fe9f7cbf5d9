#include "avalanche/fssa_checks.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "errors.hpp"

namespace granflow::avalanche {

namespace {

// A bad number gets one line naming the option (NaN fails every comparison).
void require(bool ok, const std::string& option, double value, const char* what) {
  if (!ok) throw UsageError(fmt::format("{} {} must be {}", option, value, what));
}

}  // namespace

void check_fssa_options(const LoadOptions& load, const FssaOptions& o, bool steady_given) {
  if (o.bootstrap < 1) throw UsageError(fmt::format("--bootstrap {} must be >= 1", o.bootstrap));
  if (!(o.confidence > 0 && o.confidence < 1))
    throw UsageError(fmt::format("--confidence {} must be in (0, 1)", o.confidence));
  if (o.threshold.absolute)
    require(*o.threshold.absolute >= 0 && std::isfinite(*o.threshold.absolute), "--threshold", *o.threshold.absolute,
            "finite and >= 0");
  const double multiple = o.threshold.multiple;
  require(multiple >= 0 && std::isfinite(multiple), "--threshold-multiple", multiple, "finite and >= 0");
  const double relative = load.relative_threshold;
  require(relative >= 0 && std::isfinite(relative), "--relative-threshold", relative, "finite and >= 0");
  require(load.merge_rise >= 0 && std::isfinite(load.merge_rise), "--merge-rise", load.merge_rise, "finite and >= 0");
  if (steady_given) require(std::isfinite(load.steady_strain), "--steady-strain", load.steady_strain, "finite");
  require(o.fit.fit_min_size >= 0 && std::isfinite(o.fit.fit_min_size), "--fit-min-size", o.fit.fit_min_size,
          "finite and >= 0");
  for (double m : o.threshold.scan) require(m > 0 && std::isfinite(m), "--scan", m, "finite and > 0");
  if (o.blocks < 1) throw UsageError(fmt::format("--bootstrap-blocks {} must be >= 1", o.blocks));
  if (o.fit.bins_per_decade < 1 || o.fit.bins_per_decade > 1000)
    throw UsageError(fmt::format("--bins-per-decade {} must be in [1, 1000]", o.fit.bins_per_decade));
}

}  // namespace granflow::avalanche
