// Run-file and checkpoint I/O: round trips, resume truncation, error paths.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/h5.hpp"
#include "io/run_file.hpp"
#include "io/format_version.hpp"
#include "tests/support/temp_dir.hpp"
#include <fmt/format.h>

namespace granflow {
namespace {

// A checkpoint that counted `frames` frames and `samples` samples.
io::Checkpoint kept(std::int64_t frames, std::int64_t samples) {
  io::Checkpoint c;
  c.frames_written = frames;
  c.samples_written = samples;
  return c;
}

namespace fs = std::filesystem;

class RunFileTest : public test_support::TempDirTest {};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

constexpr int kParticles = 5;
constexpr double kBox = 7.5;

io::RunHeader make_header(int d) {
  io::RunHeader h;
  h.dimension = d;
  h.box_length = kBox;
  for (int i = 0; i < kParticles; ++i) {
    h.species.push_back(i % 2);
    h.radius.push_back(i % 2 ? 0.7 : 0.5);
  }
  h.config_toml = "[system]\ndimension = " + std::to_string(d) + "\nnote = \"quotes ' and \\\" é\"\n";
  h.mode = "md";
  h.provenance = {{"code_version", "v0.1-test"}, {"host", "box"}, {"compiler", "g++ 12"}};
  return h;
}

std::vector<double> ramp(std::size_t n, double start) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = start + 0.25 * static_cast<double>(i);
  return v;
}

StateObservables make_observables(int d, double seed, bool all_tensors) {
  StateObservables o;
  const auto dd = static_cast<std::size_t>(d * d);
  o.potential_energy = seed + 0.1;
  o.kinetic_energy = seed + 0.2;
  o.pressure_tensor = ramp(dd, seed + 1);
  if (all_tensors) {
    o.pressure_tensor_kinetic = ramp(dd, seed + 2);
    o.pressure_tensor_elastic = ramp(dd, seed + 3);
    o.pressure_tensor_damping = ramp(dd, seed + 4);
  }
  o.pressure = seed + 0.3;
  o.shear_stress = -seed - 0.4;
  o.coordination = seed + 0.5;
  o.coordination_no_rattlers = seed + 0.6;
  return o;
}

io::Frame make_frame(int d, int k) {
  io::Frame f;
  f.step = 1000 * k + 7;
  f.time = 0.5 * k + 0.125;
  f.strain = 0.01 * k;
  f.lees_edwards_offset = -1.5 + 0.75 * k;  // nonzero for every k used here
  f.position = ramp(static_cast<std::size_t>(kParticles * d), 10.0 * k);
  f.velocity = ramp(static_cast<std::size_t>(kParticles * d), -10.0 * k - 3);
  f.observables = make_observables(d, 100.0 * k, true);
  return f;
}

io::Sample make_sample(int d, std::int64_t i) {
  io::Sample s;
  s.step = 10 * i;
  s.time = 0.01 * static_cast<double>(i);
  s.strain = 1e-4 * static_cast<double>(i);
  s.observables = make_observables(d, static_cast<double>(i), false);
  return s;
}

void expect_observables_eq(const StateObservables& a, const StateObservables& b) {
  EXPECT_EQ(a.potential_energy, b.potential_energy);
  EXPECT_EQ(a.kinetic_energy, b.kinetic_energy);
  EXPECT_EQ(a.pressure_tensor, b.pressure_tensor);
  EXPECT_EQ(a.pressure_tensor_kinetic, b.pressure_tensor_kinetic);
  EXPECT_EQ(a.pressure_tensor_elastic, b.pressure_tensor_elastic);
  EXPECT_EQ(a.pressure_tensor_damping, b.pressure_tensor_damping);
  EXPECT_EQ(a.pressure, b.pressure);
  EXPECT_EQ(a.shear_stress, b.shear_stress);
  EXPECT_EQ(a.coordination, b.coordination);
  EXPECT_EQ(a.coordination_no_rattlers, b.coordination_no_rattlers);
}

void expect_frame_eq(const io::Frame& a, const io::Frame& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_EQ(a.lees_edwards_offset, b.lees_edwards_offset);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.velocity, b.velocity);
  expect_observables_eq(a.observables, b.observables);
}

void expect_sample_eq(const io::Sample& a, const io::Sample& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.strain, b.strain);
  expect_observables_eq(a.observables, b.observables);
}

// Writes frames 0..frames-1 and samples 0..samples-1 of the make_* family.
void write_run(const fs::path& path, int d, int frames, int samples) {
  io::RunFileWriter w = io::RunFileWriter::create(path, make_header(d), false);
  for (int k = 0; k < frames; ++k) w.write_frame(make_frame(d, k));
  for (int i = 0; i < samples; ++i) w.append_sample(make_sample(d, i));
  EXPECT_EQ(w.frames_written(), frames);
  EXPECT_EQ(w.samples_written(), samples);
}  // the destructor flushes the partial sample block

// Runs f and returns the IoError message ("" if nothing was thrown).
template <class F>
std::string io_error_of(F&& f) {
  try {
    f();
  } catch (const io::IoError& e) {
    return e.what();
  }
  return "";
}

class RunFileDims : public RunFileTest, public ::testing::WithParamInterface<int> {};

TEST_P(RunFileDims, RoundTripFramesSamplesHeader) {
  const int d = GetParam();
  const fs::path path = file("run.h5");
  write_run(path, d, 3, 2500);  // 2500 = two full blocks of 1024 + a partial one

  const io::RunFileReader r(path);
  const io::RunHeader want = make_header(d);
  const io::RunHeader got = r.header();
  EXPECT_EQ(got.dimension, d);
  EXPECT_EQ(got.box_length, kBox);
  EXPECT_EQ(got.species, want.species);
  EXPECT_EQ(got.radius, want.radius);
  EXPECT_EQ(got.config_toml, want.config_toml);
  EXPECT_EQ(got.mode, want.mode);
  EXPECT_EQ(got.provenance, want.provenance);

  ASSERT_EQ(r.frame_count(), 3);
  for (int k = 0; k < 3; ++k) expect_frame_eq(r.frame(k), make_frame(d, k));

  const std::vector<io::Sample> samples = r.samples();
  ASSERT_EQ(samples.size(), 2500u);
  for (int i = 0; i < 2500; ++i) expect_sample_eq(samples[i], make_sample(d, i));
}

// A frame whose particle arrays come as rows is written block by block:
// over two blocks of the writer's and a part, it reads back as the whole
// arrays it stands for, and a rows-given and a whole frame mix in one file.
TEST_P(RunFileDims, FrameGivenAsRowsReadsBackAsItsArrays) {
  const int d = GetParam();
  const int n = 9001;
  io::RunHeader h = make_header(d);
  h.species.assign(n, 1);
  h.radius.assign(n, 0.7);
  const fs::path path = file("rows.h5");
  io::Frame whole = make_frame(d, 1);
  whole.position = ramp(static_cast<std::size_t>(n * d), 3.0);
  whole.velocity = ramp(static_cast<std::size_t>(n * d), -5.0);
  io::Frame rows = whole;
  rows.position.clear();
  rows.velocity.clear();
  std::int64_t asked = 0;  // rows handed out, to show the writer asked in blocks, each once
  const auto rows_of = [&asked, d](const std::vector<double>& v) {
    return [&v, &asked, d](std::int64_t first, std::int64_t count, double* out) {
      EXPECT_LT(count, std::int64_t(v.size() / d));
      asked += count;
      std::copy(v.begin() + first * d, v.begin() + (first + count) * d, out);
    };
  };
  rows.position_rows = rows_of(whole.position);
  rows.velocity_rows = rows_of(whole.velocity);
  {
    io::RunFileWriter w = io::RunFileWriter::create(path, h, false);
    w.write_frame(rows);
    w.write_frame(whole);
  }
  EXPECT_EQ(asked, 2 * n);
  const io::RunFileReader r(path);
  ASSERT_EQ(r.frame_count(), 2);
  expect_frame_eq(r.frame(0), whole);
  expect_frame_eq(r.frame(1), whole);
}

TEST_P(RunFileDims, BoxEdgesHoldOffsetInSecondLatticeVector) {
  const int d = GetParam();
  const fs::path path = file("run.h5");
  write_run(path, d, 3, 0);

  const io::h5::File f = io::h5::open_file(path, false);
  const io::h5::Dataset edges = io::h5::open_dataset(f, "/particles/all/box/edges/value");
  EXPECT_EQ(io::h5::shape(edges), (std::vector<hsize_t>{3, static_cast<hsize_t>(d), static_cast<hsize_t>(d)}));
  const std::vector<double> m = io::h5::read_all<double>(edges);
  for (int k = 0; k < 3; ++k) {
    const double* a = &m[static_cast<std::size_t>(k * d * d)];
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) {
        const double want = i == j ? kBox : (i == 1 && j == 0 ? make_frame(d, k).lees_edwards_offset : 0.0);
        EXPECT_EQ(a[i * d + j], want) << "frame " << k << " entry " << i << "," << j;
      }
  }
  EXPECT_EQ(io::h5::read_all<std::int64_t>(f, "/particles/all/box/edges/step"),
            (std::vector<std::int64_t>{7, 1007, 2007}));
  EXPECT_EQ(io::h5::read_all<std::int64_t>(f, "/observables/shear_stress/step"),
            (std::vector<std::int64_t>{7, 1007, 2007}));
  EXPECT_EQ(io::h5::read_attribute<int>(io::h5::open_group(f, "/particles/all/box"), "dimension"), d);
}

INSTANTIATE_TEST_SUITE_P(Dimensions, RunFileDims, ::testing::Values(2, 3));

TEST_F(RunFileTest, H5mdMetadata) {
  const fs::path path = file("run.h5");
  write_run(path, 3, 1, 1);
  const io::h5::File f = io::h5::open_file(path, false);
  const io::h5::Group creator = io::h5::open_group(f, "/h5md/creator");
  EXPECT_EQ(io::h5::read_attribute<std::string>(creator, "name"), "granflow");
  EXPECT_EQ(io::h5::read_attribute<std::string>(creator, "version"), "v0.1-test");
  EXPECT_FALSE(io::h5::read_attribute<std::string>(io::h5::open_group(f, "/h5md/author"), "name").empty());
  const io::h5::Group prov = io::h5::open_group(f, "/granflow/provenance");
  EXPECT_EQ(io::h5::read_attribute<std::string>(io::h5::open_group(f, "/granflow"), "format_version"),
            fmt::format("{}.{}", io::kFormatMajor, io::kFormatMinor));
  EXPECT_EQ(io::h5::read_attribute<std::string>(prov, "hdf5_version"), io::h5::library_version());
  EXPECT_EQ(io::h5::read_attribute<double>(io::h5::open_group(f, "/granflow"), "box_length"), kBox);
}

TEST_F(RunFileTest, CreateRefusesExistingFileAndLeavesItUntouched) {
  const fs::path path = file("run.h5");
  write_run(path, 3, 2, 10);
  const std::string before = slurp(path);

  const std::string message = io_error_of([&] { io::RunFileWriter::create(path, make_header(3), false); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("--overwrite"), std::string::npos) << message;
  EXPECT_EQ(slurp(path), before);

  const fs::path text = file("notes.txt");
  write_text(text, "not mine\n");
  EXPECT_NE(io_error_of([&] { io::RunFileWriter::create(text, make_header(3), false); }), "");
  EXPECT_EQ(slurp(text), "not mine\n");

  // With overwrite the old content is replaced by an empty run.
  { io::RunFileWriter::create(path, make_header(2), true); }
  const io::RunFileReader r(path);
  EXPECT_EQ(r.frame_count(), 0);
  EXPECT_EQ(r.header().dimension, 2);
}

TEST_F(RunFileTest, ReopenKeepsPrefixThenAppends) {
  const int d = 3;
  const fs::path path = file("run.h5");
  write_run(path, d, 3, 2500);
  // Truncation happens at reopen, even if nothing is appended afterwards.
  { io::RunFileWriter::reopen(path, kept(2, 1000), io::ResumeRecord{}); }
  {
    const io::RunFileReader r(path);
    EXPECT_EQ(r.frame_count(), 2);
    EXPECT_EQ(r.samples().size(), 1000u);
  }
  {
    io::RunFileWriter w = io::RunFileWriter::reopen(path, kept(2, 1000), io::ResumeRecord{});
    EXPECT_EQ(w.frames_written(), 2);
    EXPECT_EQ(w.samples_written(), 1000);
    w.write_frame(make_frame(d, 9));
    for (int i = 0; i < 500; ++i) w.append_sample(make_sample(d, 5000 + i));
    EXPECT_EQ(w.frames_written(), 3);
    EXPECT_EQ(w.samples_written(), 1500);
  }
  const io::RunFileReader r(path);
  ASSERT_EQ(r.frame_count(), 3);
  expect_frame_eq(r.frame(0), make_frame(d, 0));
  expect_frame_eq(r.frame(1), make_frame(d, 1));
  expect_frame_eq(r.frame(2), make_frame(d, 9));
  const std::vector<io::Sample> samples = r.samples();
  ASSERT_EQ(samples.size(), 1500u);
  for (int i = 0; i < 1000; ++i) expect_sample_eq(samples[i], make_sample(d, i));
  for (int i = 0; i < 500; ++i) expect_sample_eq(samples[1000 + i], make_sample(d, 5000 + i));

  // Every per-frame dataset was truncated, not only the ones read above.
  const io::h5::File f = io::h5::open_file(path, false);
  EXPECT_EQ(io::h5::shape(io::h5::open_dataset(f, "/observables/pressure_tensor_damping/time")).at(0), 3u);
  EXPECT_EQ(io::h5::shape(io::h5::open_dataset(f, "/granflow/series/pressure_tensor")).at(0), 1500u);
}

// The run file is open only during a write: between writes no HDF5 file is
// open (a writer killed there leaves a closed file), what was flushed reads
// back through another handle, and buffered table rows keep their order.
TEST_F(RunFileTest, FileIsClosedBetweenWrites) {
  const int d = 3;
  const fs::path path = file("run.h5");
  io::RunFileWriter w = io::RunFileWriter::create(path, make_header(d), false);
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE), 0);
  w.write_frame(make_frame(d, 0));
  for (int i = 0; i < 10; ++i) w.append_sample(make_sample(d, i));
  for (int i = 0; i < 3; ++i) w.append_table_row("aqs", io::TableRow{{{"step", i}}, {{"strain", {0.5 * i}, {}, ""}}});
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE), 0);
  EXPECT_EQ(w.table_rows("aqs"), 3);
  w.flush();
  EXPECT_EQ(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE), 0);
  {
    const io::RunFileReader r(path);
    EXPECT_EQ(r.samples().size(), 10u);
    EXPECT_EQ(r.table_counts("aqs", "step"), (std::vector<std::int64_t>{0, 1, 2}));
  }
  w.append_table_row("aqs", io::TableRow{{{"step", 3}}, {{"strain", {1.5}, {}, ""}}});
  w.write_frame(make_frame(d, 1));  // writes the pending row first
  w.append_sample(make_sample(d, 10));
  w.flush();
  const io::RunFileReader r(path);
  ASSERT_EQ(r.frame_count(), 2);
  expect_frame_eq(r.frame(1), make_frame(d, 1));
  EXPECT_EQ(r.samples().size(), 11u);
  EXPECT_EQ(r.table_column("aqs", "strain"), (std::vector<double>{0, 0.5, 1, 1.5}));
}

TEST_F(RunFileTest, ReopenRefusesToKeepMoreThanStored) {
  const fs::path path = file("run.h5");
  write_run(path, 2, 2, 100);
  EXPECT_NE(io_error_of([&] { io::RunFileWriter::reopen(path, kept(3, 10), io::ResumeRecord{}); }).find("has 2 frames"),
            std::string::npos);
  EXPECT_NE(
      io_error_of([&] { io::RunFileWriter::reopen(path, kept(1, 101), io::ResumeRecord{}); }).find("has 100 samples"),
      std::string::npos);
  EXPECT_EQ(io::RunFileReader(path).frame_count(), 2);
}

TEST_F(RunFileTest, NegativeIndexAndRange) {
  const fs::path path = file("run.h5");
  write_run(path, 3, 3, 0);
  const io::RunFileReader r(path);
  expect_frame_eq(r.frame(-1), make_frame(3, 2));
  expect_frame_eq(r.frame(-3), make_frame(3, 0));
  for (std::int64_t bad : {3, 100, -4}) {
    const std::string message = io_error_of([&] { r.frame(bad); });
    EXPECT_NE(message.find("0..2"), std::string::npos) << bad << ": " << message;
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  }
}

TEST_F(RunFileTest, WriteFrameRejectsWrongSizes) {
  const fs::path path = file("run.h5");
  io::RunFileWriter w = io::RunFileWriter::create(path, make_header(3), false);
  io::Frame f = make_frame(3, 0);
  f.position.pop_back();
  EXPECT_NE(io_error_of([&] { w.write_frame(f); }).find("/particles/all/position"), std::string::npos);
  io::Sample s = make_sample(3, 0);
  s.observables.pressure_tensor.resize(4);
  EXPECT_NE(io_error_of([&] { w.append_sample(s); }).find("pressure_tensor"), std::string::npos);
  EXPECT_EQ(w.frames_written(), 0);
  EXPECT_EQ(w.samples_written(), 0);
}

// ---- checkpoints ---------------------------------------------------------

io::Checkpoint make_checkpoint(int d, double seed) {
  io::Checkpoint c;
  c.config_toml = "[md]\ndt = 0.01\n# seed " + std::to_string(seed) + "\n";
  c.dimension = d;
  c.box_length = 12.0 + seed;
  c.step = 123456789012LL;
  c.time = 1.0 / 3.0 + seed;
  c.strain = 0.1 + seed;
  c.continuous_offset = 37.25 + seed;  // continuous, beyond L/2
  c.tag = {4, 2, 0, 3, 1};
  c.species = {1, 0, 1, 0, 1};
  c.radius = {0.7, 0.5, 0.7, 0.5, 0.7};
  const std::size_t nd = 5 * static_cast<std::size_t>(d);
  c.position = ramp(nd, seed + std::sqrt(2.0));
  c.velocity = ramp(nd, -seed);
  c.force = ramp(nd, seed * 1e-300);
  c.build_position = ramp(nd, seed + 1e-17);
  // Values a text or float round trip would alter.
  c.velocity[0] = -0.0;
  c.velocity[1] = std::numeric_limits<double>::denorm_min();
  c.force[0] = std::bit_cast<double>(std::uint64_t{0x7ff8dead0000beefULL});  // NaN payload
  c.force[1] = -std::numeric_limits<double>::infinity();
  c.build_offset = std::nextafter(c.continuous_offset, 0.0);
  c.build_strain = std::nextafter(c.strain, 1.0);
  c.frames_written = 17;
  c.samples_written = 4242;
  return c;
}

std::vector<std::uint64_t> bits(const std::vector<double>& v) {
  std::vector<std::uint64_t> b;
  for (double x : v) b.push_back(std::bit_cast<std::uint64_t>(x));
  return b;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_checkpoint_bitwise_eq(const io::Checkpoint& a, const io::Checkpoint& b) {
  EXPECT_EQ(a.config_toml, b.config_toml);
  EXPECT_EQ(a.dimension, b.dimension);
  EXPECT_EQ(bits(a.box_length), bits(b.box_length));
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(bits(a.time), bits(b.time));
  EXPECT_EQ(bits(a.strain), bits(b.strain));
  EXPECT_EQ(bits(a.continuous_offset), bits(b.continuous_offset));
  EXPECT_EQ(a.tag, b.tag);
  EXPECT_EQ(a.species, b.species);
  EXPECT_EQ(bits(a.radius), bits(b.radius));
  EXPECT_EQ(bits(a.position), bits(b.position));
  EXPECT_EQ(bits(a.velocity), bits(b.velocity));
  EXPECT_EQ(bits(a.force), bits(b.force));
  EXPECT_EQ(bits(a.build_position), bits(b.build_position));
  EXPECT_EQ(bits(a.build_offset), bits(b.build_offset));
  EXPECT_EQ(bits(a.build_strain), bits(b.build_strain));
  EXPECT_EQ(a.frames_written, b.frames_written);
  EXPECT_EQ(a.samples_written, b.samples_written);
}

TEST_F(RunFileTest, CheckpointRoundTripIsBitwise) {
  for (int d : {2, 3}) {
    const fs::path path = file("ckpt" + std::to_string(d) + ".h5");
    const io::Checkpoint c = make_checkpoint(d, 0.5);
    io::write_checkpoint(path, c);
    expect_checkpoint_bitwise_eq(io::read_checkpoint(path), c);
  }
}

TEST_F(RunFileTest, CheckpointWithEmptyArraysRoundTrips) {
  const fs::path path = file("ckpt.h5");
  io::Checkpoint c = make_checkpoint(3, 1.0);
  c.build_position.clear();
  c.config_toml.clear();
  io::write_checkpoint(path, c);
  expect_checkpoint_bitwise_eq(io::read_checkpoint(path), c);
}

TEST_F(RunFileTest, CheckpointReplaceLeavesNoTmpAndNewContent) {
  const fs::path path = file("ckpt.h5");
  io::write_checkpoint(path, make_checkpoint(3, 1.0));
  const io::Checkpoint newer = make_checkpoint(3, 2.0);
  write_checkpoint(path, newer);
  EXPECT_FALSE(fs::exists(file("ckpt.h5.tmp")));
  expect_checkpoint_bitwise_eq(io::read_checkpoint(path), newer);
  // Only the checkpoint is left in the directory.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

// ---- errors and file kinds -----------------------------------------------

TEST_F(RunFileTest, NonHdf5AndMissingFilesGiveIoErrorNamingTheFile) {
  const fs::path text = file("plain.txt");
  write_text(text, "hello\n");
  const fs::path missing = file("missing.h5");
  for (const fs::path& p : {text, missing}) {
    for (const std::string& message :
         {io_error_of([&] { io::RunFileReader r(p); }), io_error_of([&] { io::read_checkpoint(p); }),
          io_error_of([&] { io::RunFileWriter::reopen(p, kept(0, 0), io::ResumeRecord{}); })}) {
      // Appended, not "'" + p.string(): GCC 12 warns -Wrestrict falsely
      // inside operator+(const char*, string&&) (GCC bug 105651).
      std::string quoted(1, '\'');
      quoted.append(p.string()).append(1, '\'');
      EXPECT_NE(message.find(quoted), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
  EXPECT_NE(io_error_of([&] { io::RunFileReader r(text); }).find("not an HDF5 file"), std::string::npos);
  EXPECT_NE(io_error_of([&] { io::RunFileReader r(missing); }).find("no such file"), std::string::npos);
}

TEST_F(RunFileTest, WrongKindOfGranflowFileIsRefused) {
  const fs::path run = file("run.h5");
  const fs::path ckpt = file("ckpt.h5");
  write_run(run, 3, 1, 1);
  io::write_checkpoint(ckpt, make_checkpoint(3, 0.0));
  EXPECT_NE(io_error_of([&] { io::RunFileReader r(ckpt); }).find("checkpoint, not a run file"), std::string::npos);
  EXPECT_NE(io_error_of([&] { io::read_checkpoint(run); }).find("not a granflow checkpoint"), std::string::npos);

  // Some other HDF5 file.
  { io::h5::File other = io::h5::create_file(file("other.h5"), true); }
  EXPECT_NE(io_error_of([&] { io::RunFileReader r(file("other.h5")); }).find("has no /h5md: not a granflow run file"),
            std::string::npos);
}

TEST_F(RunFileTest, IsCheckpointFile) {
  const fs::path run = file("run.h5");
  const fs::path ckpt = file("ckpt.h5");
  const fs::path text = file("plain.txt");
  write_run(run, 2, 1, 1);
  io::write_checkpoint(ckpt, make_checkpoint(2, 0.0));
  write_text(text, "x");
  EXPECT_TRUE(io::is_checkpoint_file(ckpt));
  EXPECT_FALSE(io::is_checkpoint_file(run));
  EXPECT_FALSE(io::is_checkpoint_file(text));
  EXPECT_FALSE(io::is_checkpoint_file(file("missing.h5")));
}

TEST_F(RunFileTest, WriterIsMoveOnlyAndFlushesOnce) {
  const fs::path path = file("run.h5");
  {
    io::RunFileWriter a = io::RunFileWriter::create(path, make_header(3), false);
    a.append_sample(make_sample(3, 1));
    io::RunFileWriter b = std::move(a);
    b.append_sample(make_sample(3, 2));
    EXPECT_EQ(b.samples_written(), 2);
  }
  const std::vector<io::Sample> samples = io::RunFileReader(path).samples();
  ASSERT_EQ(samples.size(), 2u);
  expect_sample_eq(samples[1], make_sample(3, 2));
}

}  // namespace
}  // namespace granflow
