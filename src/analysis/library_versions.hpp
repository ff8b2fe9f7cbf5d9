// The versions of the analysis's libraries this build runs with (FFTW and
// NLopt from the libraries themselves, Eigen from its headers), for the
// provenance of analysis files.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace granflow::analysis {

std::vector<std::pair<std::string, std::string>> library_versions();

}  // namespace granflow::analysis
