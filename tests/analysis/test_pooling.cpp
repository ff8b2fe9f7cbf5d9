// Run files in, results out: two inputs pooled equal one input holding
// both (and merging two analyses equals one), the field is read from
// velocity (MD) or displacement (AQS), and a file with neither is refused.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>

#include "analysis/cluster_accumulator.hpp"
#include "analysis/correlation_accumulator.hpp"
#include "analysis/pdf_accumulator.hpp"
#include "analysis/pipeline.hpp"
#include "analysis/spectrum_accumulator.hpp"
#include "analysis/run_input.hpp"
#include "io/run_file.hpp"
#include "synthetic.hpp"

namespace granflow::analysis {
namespace {

namespace fs = std::filesystem;

template <int D>
io::Frame frame_of(const Snapshot<D>& s, int k) {
  io::Frame f;
  f.step = 100 * k;
  f.strain = 0.1 * k;
  f.lees_edwards_offset = s.box.offset;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int a = 0; a < D; ++a) {
      f.position.push_back(s.position[i][a]);
      f.velocity.push_back(s.field[i][a]);
    }
  f.observables.pressure_tensor.assign(D * D, 0.0);
  f.observables.pressure_tensor_kinetic = f.observables.pressure_tensor_elastic =
      f.observables.pressure_tensor_damping = f.observables.pressure_tensor;
  return f;
}

template <int D>
void write_run(const fs::path& path, const std::vector<Snapshot<D>>& snaps, int first) {
  io::RunHeader h;
  h.dimension = D;
  h.box_length = snaps[0].box.L;
  for (std::size_t i = 0; i < snaps[0].size(); ++i) {
    h.species.push_back(int(i % 2));
    h.radius.push_back(snaps[0].radius[i]);
  }
  h.config_toml = "# test";
  h.mode = "md";
  io::RunFileWriter w = io::RunFileWriter::create(path, h, true);
  for (std::size_t k = 0; k < snaps.size(); ++k) w.write_frame(frame_of(snaps[k], first + int(k)));
  w.flush();
}

template <int D>
Pipeline analyse(const std::vector<fs::path>& files, const AnalysisOptions& o) {
  std::unique_ptr<Pipeline> an;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const RunInput in = open_run_input(files[f], -1e9, 1e9);
    if (!an) an = std::make_unique<Pipeline>(o, in.dimension, in.box_length, in.particles);
    for (std::size_t s = 0; s < in.frames.size(); ++s) {
      const Snapshot<D> snap = read_snapshot<D>(in, s);
      an->add(snap, {int(f), in.frames[s], snap.step, snap.strain, snap.box.offset});
    }
  }
  return std::move(*an);
}

// Every accumulator's results of two finished pipelines are equal.
void expect_same(const Pipeline& pa, const Pipeline& pb) {
  const SpectrumResults& sa = pa.find<SpectrumAccumulator>()->results();
  const SpectrumResults& sb = pb.find<SpectrumAccumulator>()->results();
  EXPECT_EQ(sa.e, sb.e);
  EXPECT_EQ(sa.beta, sb.beta);
  EXPECT_EQ(sa.beta_stderr, sb.beta_stderr);
  const CorrelationResults& ca = pa.find<CorrelationAccumulator>()->results();
  const CorrelationResults& cb = pb.find<CorrelationAccumulator>()->results();
  EXPECT_EQ(ca.c_pair, cb.c_pair);
  EXPECT_EQ(ca.c_field, cb.c_field);
  const PdfResults& a = pa.find<PdfAccumulator>()->results();
  const PdfResults& b = pb.find<PdfAccumulator>()->results();
  ASSERT_EQ(a.du.size(), b.du.size());
  for (std::size_t c = 0; c < a.du.size(); ++c) {
    EXPECT_EQ(a.du[c].density, b.du[c].density);
    EXPECT_EQ(a.du[c].kurtosis, b.du[c].kurtosis);
  }
  for (std::size_t c = 0; c < a.omega.size(); ++c) EXPECT_EQ(a.omega[c].density, b.omega[c].density);
  const ClusterResults& ka = pa.find<ClusterAccumulator>()->results();
  const ClusterResults& kb = pb.find<ClusterAccumulator>()->results();
  EXPECT_EQ(ka.size_pdf, kb.size_pdf);
  EXPECT_EQ(ka.clusters.fit.alpha, kb.clusters.fit.alpha);
  EXPECT_EQ(ka.multiaxial_fraction, kb.multiaxial_fraction);
}

template <int D>
void expect_pooling_exact() {
  const fs::path dir =
      fs::temp_directory_path() / ("granflow_pool_" + std::to_string(D) + "_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const double L = 8;
  std::vector<Snapshot<D>> snaps;
  for (int k = 0; k < 4; ++k)
    snaps.push_back(test::random_snapshot<D>(D == 3 ? 400 : 150, L, (0.3 * k - 0.5) * L / 2, 40 + k));
  write_run<D>(dir / "a.h5", {snaps[0], snaps[1]}, 0);
  write_run<D>(dir / "b.h5", {snaps[2], snaps[3]}, 2);
  write_run<D>(dir / "both.h5", snaps, 0);
  AnalysisOptions o;
  o.fit_k_max = 2 * M_PI / kMeanDiameter;
  Pipeline two = analyse<D>({dir / "a.h5", dir / "b.h5"}, o);
  Pipeline one = analyse<D>({dir / "both.h5"}, o);
  two.finish();
  one.finish();
  expect_same(two, one);
  Pipeline merged = analyse<D>({dir / "a.h5"}, o);
  merged.merge(analyse<D>({dir / "b.h5"}, o));
  EXPECT_EQ(merged.records().size(), 4u);
  merged.finish();
  expect_same(merged, one);
  // Only a strain window: frames 1..2 of both.h5.
  const RunInput window = open_run_input(dir / "both.h5", 0.05, 0.25);
  EXPECT_EQ(window.frames, (std::vector<std::int64_t>{1, 2}));
  EXPECT_THROW(open_run_input(dir / "both.h5", 5, 6), io::IoError);
  fs::remove_all(dir);
}

TEST(Pooling, TwoInputsEqualOneHoldingBoth3D) { expect_pooling_exact<3>(); }
TEST(Pooling, TwoInputsEqualOneHoldingBoth2D) { expect_pooling_exact<2>(); }

TEST(RunInput, ReadsDisplacementWhenThereIsNoVelocity) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_aqs_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto s = test::random_snapshot<3>(50, 6.0, 1.0, 2);
  write_run<3>(dir / "aqs.h5", {s}, 0);
  {
    // Turn it into the AQS layout: the field becomes /particles/all/displacement, the mode aqs.
    io::h5::File f = io::h5::open_file(dir / "aqs.h5", true);
    ASSERT_GE(H5Lmove(f, "/particles/all/velocity", f, "/particles/all/displacement", H5P_DEFAULT, H5P_DEFAULT), 0);
    const io::h5::Group prov = io::h5::open_group(f, "/granflow/provenance");
    ASSERT_GE(H5Adelete(prov, "mode"), 0);
    io::h5::write_attribute(prov, "mode", std::string("aqs"));
  }
  const RunInput in = open_run_input(dir / "aqs.h5", -1, 1);
  EXPECT_EQ(in.field_path, "/particles/all/displacement/value");
  const Snapshot<3> got = read_snapshot<3>(in, 0);
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(got.field[i], s.field[i]);
  EXPECT_NEAR(got.box.offset, 1.0, 0);
  {
    io::h5::File f = io::h5::open_file(dir / "aqs.h5", true);
    ASSERT_GE(H5Ldelete(f, "/particles/all/displacement", H5P_DEFAULT), 0);
  }
  try {
    open_run_input(dir / "aqs.h5", -1, 1);
    ADD_FAILURE() << "a run file without a field was accepted";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("aqs.h5"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granflow::analysis
