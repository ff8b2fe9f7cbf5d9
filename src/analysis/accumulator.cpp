#include "analysis/accumulator.hpp"

#include <cmath>

#include "io/h5.hpp"

namespace granflow::analysis {

void write_vector(hid_t group, const std::string& name, const std::vector<double>& v) {
  io::h5::write_dataset<double>(group, name, {v.size()}, v);
}

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace granflow::analysis
