#include "analysis/output.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "io/atomic_write.hpp"
#include "io/format_version.hpp"
#include "io/h5.hpp"

namespace granflow::analysis {

namespace {

std::string units(double d_m) {
  return fmt::format(
      "code units: lengths in 2 R_S = 1 (d_m = {:g}), wavenumbers in 1/length, mass m = 1, times as in the run "
      "file; e(k) = (rho_0/2)|du_hat|^2 with rho_0 = N/L^d",
      d_m);
}

void write_snapshots(hid_t root, const std::vector<SnapshotRecord>& records) {
  const io::h5::Group g = io::h5::create_group(root, "snapshots");
  std::vector<std::int64_t> input, frame, step;
  std::vector<double> strain, offset;
  for (const auto& s : records) {
    input.push_back(s.input);
    frame.push_back(s.frame);
    step.push_back(s.step);
    strain.push_back(s.strain);
    offset.push_back(s.offset);
  }
  const hsize_t n = input.size();
  io::h5::write_dataset<std::int64_t>(g, "input", {n}, input);
  io::h5::write_dataset<std::int64_t>(g, "frame", {n}, frame);
  io::h5::write_dataset<std::int64_t>(g, "step", {n}, step);
  io::h5::write_dataset<double>(g, "strain", {n}, strain);
  io::h5::write_dataset<double>(g, "lees_edwards_offset", {n}, offset);
}

}  // namespace

void write_analysis_file(const std::filesystem::path& path, const Pipeline& pipeline, const OutputMeta& meta) {
  io::write_atomically(path, [&](const std::filesystem::path& tmp) {
    io::h5::File file = io::h5::create_file(tmp, true);
    io::write_format_version(file);
    {
      const io::h5::Group prov = io::h5::create_group(file, "/granflow/provenance", true);
      io::h5::write_string_dataset(prov, "options", meta.options_json);
      io::h5::write_attribute(prov, "mode", std::string("analyze"));
      io::h5::write_attribute(prov, "inputs", meta.inputs);
      io::h5::write_attribute(prov, "input_modes", meta.input_modes);
      for (const auto& [k, v] : meta.provenance) io::h5::write_attribute(prov, k, v);
    }
    const AnalysisSetup& s = pipeline.setup();
    const io::h5::Group root = io::h5::create_group(file, "/analysis", true);
    io::h5::write_attribute(root, "units", units(s.mean_diameter));
    io::h5::write_attribute(root, "mean_diameter", s.mean_diameter);
    io::h5::write_attribute(root, "dimension", s.dimension);
    io::h5::write_attribute(root, "box_length", s.box_length);
    io::h5::write_attribute(root, "particles", s.particles);
    io::h5::write_attribute(root, "snapshots", std::int64_t(pipeline.records().size()));
    write_snapshots(root, pipeline.records());
    for (const auto& a : pipeline.accumulators()) a->write(root);
    if (!file.close()) throw io::IoError(fmt::format("cannot close '{}'", path.string()));
  });
}

nlohmann::json analysis_summary(const Pipeline& pipeline, double seconds) {
  nlohmann::json j;
  for (const auto& a : pipeline.accumulators()) a->summarise(j);
  j["snapshots"] = pipeline.records().size();
  j["seconds"] = seconds;
  // Totals over the snapshots, and per snapshot: a target per frame must be
  // read against the latter (a run file holds its first frame too).
  const double snapshots = double(std::max<std::size_t>(pipeline.records().size(), 1));
  nlohmann::json per;
  for (const char* part : {"spectrum", "correlation", "vorticity", "clusters", "pdf"}) {
    if (std::string(part) != "pdf") j[fmt::format("seconds_{}", part)] = pipeline.seconds(part);
    per[part] = pipeline.seconds(part) / snapshots;
  }
  j["seconds_per_snapshot"] = per;
  return j;
}

}  // namespace granflow::analysis
