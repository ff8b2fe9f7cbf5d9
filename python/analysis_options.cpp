#include "analysis_options.hpp"

#include <fmt/format.h>

#include <variant>

#include "arrays.hpp"

namespace granflow::python {

AnalysisCall analysis_call(const py::kwargs& kwargs, const analysis::Parts& parts, bool takes_method) {
  AnalysisCall call;
  call.options.parts = parts;
  for (const auto& [key_object, value] : kwargs) {
    const std::string key = py::str(key_object);
    if (key == "threads") {
      call.threads = value.is_none() ? 0 : value.cast<int>();
      if (call.threads < 0) refuse("threads must be >= 1 (0 or None: all cores)");
      continue;
    }
    if (takes_method && key == "method") {
      const std::string method = py::str(value);
      if (method != "fast" && method != "direct")
        refuse(fmt::format("method must be 'fast' (the NUFFT) or 'direct' (the reference sum), got '{}'", method));
      call.options.direct_spectrum = method == "direct";
      continue;
    }
    const analysis::NumericOption* found = nullptr;
    for (const analysis::NumericOption& opt : analysis::numeric_options())
      if (key == opt.key) found = &opt;
    if (!found) {
      std::string known = takes_method ? "threads, method" : "threads";
      for (const analysis::NumericOption& opt : analysis::numeric_options()) known += fmt::format(", {}", opt.key);
      refuse(fmt::format("unknown option '{}'; the options are {}", key, known));
    }
    if (value.is_none()) continue;  // None: the default, as when not given
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(call.options.*member)>;
          call.options.*member = value.cast<T>();
        },
        found->member);
    if (found->scaling != analysis::Scaling::none) call.lengths_given.insert(found->flag);
  }
  return call;
}

analysis::AnalysisOptions resolved(const AnalysisCall& call, double mean_diameter) {
  return analysis::with_mean_diameter(call.options, mean_diameter, call.lengths_given);
}

std::string analysis_keywords_help() {
  std::string out = "    threads: OpenMP and FFTW threads (0 or None: all cores)\n";
  for (const analysis::NumericOption& opt : analysis::numeric_options())
    out += fmt::format("    {}: {} (granflow analyze {})\n", opt.key, opt.help, opt.flag);
  return out;
}

}  // namespace granflow::python
