#include "analysis/vorticity_accumulator.hpp"

#include "analysis/pdf_accumulator.hpp"
#include "io/h5.hpp"

namespace granflow::analysis {

void VorticityAccumulator::finish(const Accumulators& earlier) {
  omega_std_.clear();
  if (const PdfAccumulator* pdf = find_accumulator<PdfAccumulator>(earlier))
    for (const Pdf& p : pdf->results().omega) omega_std_.push_back(p.std);
}

void VorticityAccumulator::write(hid_t root) const {
  const AnalysisOptions& o = setup_.options;
  const io::h5::Group g = io::h5::create_group(root, "vorticity", true);
  io::h5::write_attribute(g, "kernel", std::string("Psi(r) = exp(-|r|^2 / width^2), truncated at cut"));
  io::h5::write_attribute(g, "width", o.cg_width);
  io::h5::write_attribute(g, "cut", o.cg_cut);
  io::h5::write_attribute(g, "components", std::string(setup_.dimension == 3 ? "x y z" : "z (scalar)"));
  if (!omega_std_.empty()) io::h5::write_attribute(g, "omega_std", omega_std_);
}

}  // namespace granflow::analysis
