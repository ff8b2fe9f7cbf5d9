// The versions of the minimisers' libraries this build runs with (NLopt
// from the library itself, SUNDIALS from its headers), for the provenance
// of every file they take part in.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace granflow::minimisation {

std::vector<std::pair<std::string, std::string>> library_versions();

}  // namespace granflow::minimisation
