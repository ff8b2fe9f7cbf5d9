#include "analysis/library_versions.hpp"

#include <fftw3.h>
#include <nlopt.h>

#include <Eigen/Core>

namespace granflow::analysis {

std::vector<std::pair<std::string, std::string>> library_versions() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  return {{"fftw", fftw_version},
          {"nlopt", std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix)},
          {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                        std::to_string(EIGEN_MINOR_VERSION)}};
}

}  // namespace granflow::analysis
