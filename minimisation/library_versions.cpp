#include "minimisation/library_versions.hpp"

#include <nlopt.h>
#include <sundials/sundials_config.h>

namespace granflow::minimisation {

std::vector<std::pair<std::string, std::string>> library_versions() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  return {{"nlopt", std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix)},
          {"sundials", SUNDIALS_VERSION}};
}

}  // namespace granflow::minimisation
