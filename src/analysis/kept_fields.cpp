#include "analysis/kept_fields.hpp"

#include <fmt/format.h>

#include "io/h5.hpp"

namespace granflow::analysis {

void KeptFieldsAccumulator::write(hid_t root) const {
  const int d = setup_.dimension;
  const io::h5::Group g = io::h5::create_group(root, "fields", true);
  io::h5::write_attribute(g, "order", std::string("tag order, as the run file"));
  const hsize_t n = setup_.particles;
  for (std::size_t s = 0; s < kept_.size(); ++s) {
    const KeptFields& k = kept_[s];
    const io::h5::Group f = io::h5::create_group(g, fmt::format("snapshot_{:05}", s));
    io::h5::write_dataset<double>(f, "rho", {n}, k.rho);
    io::h5::write_dataset<double>(f, "du", {n, hsize_t(d)}, k.du);
    if (d == 3)
      io::h5::write_dataset<double>(f, "omega", {n, 3}, k.omega);
    else
      io::h5::write_dataset<double>(f, "omega", {n}, k.omega);
    io::h5::write_dataset<std::int64_t>(f, "cluster_label", {n}, k.label);
  }
}

}  // namespace granflow::analysis
