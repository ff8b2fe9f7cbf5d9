#include "analysis/pdf_accumulator.hpp"

#include <fmt/format.h>

#include "io/h5.hpp"

namespace granflow::analysis {

namespace {

std::vector<std::string> axis_names(int components) {
  return components == 1 ? std::vector<std::string>{"z"} : std::vector<std::string>{"x", "y", "z"};
}

void write_pdf(hid_t loc, const std::string& path, const std::vector<Pdf>& pdfs,
               const std::vector<std::vector<PowerSums>>& moments) {
  const io::h5::Group g = io::h5::create_group(loc, path);
  const auto names = axis_names(int(pdfs.size()) == 2 ? 3 : int(pdfs.size()));
  for (std::size_t a = 0; a < pdfs.size(); ++a) {
    const Pdf& p = pdfs[a];
    const io::h5::Group c = io::h5::create_group(g, names[a]);
    write_vector(c, "x", p.centre);
    write_vector(c, "pdf", p.density);
    write_vector(c, "gaussian", p.gaussian);
    write_vector(c, "x_scaled", p.scaled_centre);
    write_vector(c, "pdf_scaled", p.scaled_density);
    write_vector(c, "gaussian_scaled", p.scaled_gaussian);
    io::h5::write_attribute(c, "mean", p.mean);
    io::h5::write_attribute(c, "std", p.std);
    io::h5::write_attribute(c, "kurtosis", p.kurtosis);
    io::h5::write_attribute(c, "count", p.count);
  }
  // Raw power sums [snapshot, component, n/x/x^2/x^3/x^4]: they add exactly.
  std::vector<double> flat;
  for (const auto& row : moments)
    for (const PowerSums& s : row) flat.insert(flat.end(), s.s.begin(), s.s.end());
  io::h5::write_dataset<double>(g, "power_sums", {moments.size(), pdfs.size(), 5}, flat);
  io::h5::write_attribute(g, "kurtosis_definition", std::string("<(x-mu)^4>/<(x-mu)^2>^2 (Gaussian: 3)"));
}

}  // namespace

PdfAccumulator::PdfAccumulator(const AnalysisSetup& setup)
    : setup_(setup), du_values_(setup.dimension), omega_values_(setup.dimension == 3 ? 3 : 1) {}

template <int D>
void PdfAccumulator::add_snapshot(const SnapshotView<D>& v) {
  constexpr int W = kOmegaComponents<D>;
  const Snapshot<D>& s = v.snapshot;
  const std::vector<double>& omega = v.fields->omega;
  std::vector<PowerSums> du(D), om(W);
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int a = 0; a < D; ++a) {
      du_values_[a].push_back(s.field[i][a]);
      du[a].add(s.field[i][a]);
    }
    for (int a = 0; a < W; ++a) {
      omega_values_[a].push_back(omega[i * W + a]);
      om[a].add(omega[i * W + a]);
    }
  }
  du_moments_.push_back(du);
  omega_moments_.push_back(om);
}

void PdfAccumulator::merge_from(const PdfAccumulator& b) {
  for (std::size_t a = 0; a < du_values_.size(); ++a)
    du_values_[a].insert(du_values_[a].end(), b.du_values_[a].begin(), b.du_values_[a].end());
  for (std::size_t a = 0; a < omega_values_.size(); ++a)
    omega_values_[a].insert(omega_values_[a].end(), b.omega_values_[a].begin(), b.omega_values_[a].end());
  du_moments_.insert(du_moments_.end(), b.du_moments_.begin(), b.du_moments_.end());
  omega_moments_.insert(omega_moments_.end(), b.omega_moments_.begin(), b.omega_moments_.end());
}

void PdfAccumulator::finish(const Accumulators&) {
  r_ = PdfResults{};
  for (const auto& v : du_values_) r_.du.push_back(make_pdf(v, setup_.options.pdf_bins));
  for (const auto& v : omega_values_) r_.omega.push_back(make_pdf(v, setup_.options.pdf_bins));
}

void PdfAccumulator::write(hid_t root) const {
  write_pdf(root, "pdf/du", r_.du, du_moments_);
  write_pdf(root, "pdf/omega", r_.omega, omega_moments_);
}

void PdfAccumulator::summarise(nlohmann::json& j) const {
  const char* names[] = {"kurtosis_x", "kurtosis_y", "kurtosis_z"};
  for (int a = 0; a < 3; ++a) j[names[a]] = a < int(r_.du.size()) ? json_number(r_.du[a].kurtosis) : nlohmann::json();
}

std::vector<TableRow> PdfAccumulator::table() const {
  const char* names[] = {"x", "y", "z"};
  std::vector<TableRow> rows;
  for (std::size_t a = 0; a < r_.du.size(); ++a)
    rows.push_back({fmt::format("kurtosis of du_{}", names[a]), r_.du[a].kurtosis, std::nan("")});
  return rows;
}

}  // namespace granflow::analysis

namespace granflow::analysis {
template void PdfAccumulator::add_snapshot<2>(const SnapshotView<2>&);
template void PdfAccumulator::add_snapshot<3>(const SnapshotView<3>&);
}  // namespace granflow::analysis
