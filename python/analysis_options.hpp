// The options of granflow analyze as keyword arguments: each numeric option
// under its stored-options key (k_max for --k-max, ...), from the CLI's own
// registry (analysis/options.hpp), so names, defaults and checks are the
// CLI's; `threads` and, for the spectrum, `method`.
#pragma once
#include <pybind11/pybind11.h>

#include <set>
#include <string>

#include "analysis/options.hpp"

namespace granflow::python {

namespace py = pybind11;

struct AnalysisCall {
  analysis::AnalysisOptions options;
  std::set<std::string> lengths_given;  // flags of the length options given (kept, not rescaled to d_m)
  int threads = 0;                      // 0: all cores
};

// Throws ValueError for an unknown keyword (listing the known ones), a
// negative thread count or a method other than "fast" and "direct".
AnalysisCall analysis_call(const py::kwargs& kwargs, const analysis::Parts& parts, bool takes_method);

// The options as the CLI resolves them for a run of mean diameter d_m: the
// length defaults not given rescaled to it.
analysis::AnalysisOptions resolved(const AnalysisCall& call, double mean_diameter);

// The help line of every keyword analysis_call takes, for the docstrings.
std::string analysis_keywords_help();

}  // namespace granflow::python
