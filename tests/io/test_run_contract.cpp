// The run-file contract every writer and reader follows: frames carry what
// their driver has (aqs: displacement, no velocity, no time), readers say
// what a file holds and refuse what it lacks by name, the format version is
// checked, resumes are recorded, driver tables are truncated to their
// checkpoint, and a damaged checkpoint is refused with a clear message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <string>

#include "io/checkpoint.hpp"
#include "io/format_version.hpp"
#include "io/io_error.hpp"
#include "io/run_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;
constexpr int kN = 6;

class RunContract : public test_support::TempDirTest {};

io::RunHeader header(int d, const io::RunContents& contents, const std::string& mode) {
  io::RunHeader h;
  h.dimension = d;
  h.contents = contents;
  h.box_length = 8.0;
  for (int i = 0; i < kN; ++i) {
    h.species.push_back(i % 2);
    h.radius.push_back(i % 2 ? 0.7 : 0.5);
  }
  h.config_toml = "[system]\n";
  h.mode = mode;
  h.provenance = {{"code_version", "test"}};
  return h;
}

io::Frame frame(int d, double seed, const io::RunContents& contents) {
  io::Frame f;
  f.step = std::int64_t(seed * 10);
  f.time = seed;
  f.strain = 0.01 * seed;
  f.position.assign(kN * d, 1.0 + seed);
  if (contents.velocity) f.velocity.assign(kN * d, 0.5 * seed);
  if (contents.displacement) f.displacement.assign(kN * d, -0.25 * seed);
  f.observables.pressure_tensor.assign(d * d, seed);
  f.observables.pressure_tensor_kinetic.assign(d * d, 0.0);
  f.observables.pressure_tensor_elastic.assign(d * d, seed);
  f.observables.pressure_tensor_damping.assign(d * d, 0.0);
  return f;
}

std::string io_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::IoError& e) {
    return e.what();
  }
  return "";
}

TEST_F(RunContract, AqsFramesHoldDisplacementAndNoVelocityOrTime) {
  const fs::path path = file("aqs.h5");
  {
    io::RunFileWriter w = io::RunFileWriter::create(path, header(2, io::RunContents::aqs(), "aqs"), false);
    w.write_frame(frame(2, 1, io::RunContents::aqs()));
    io::Sample s;
    s.step = 3;
    s.strain = 0.5;
    s.observables.pressure_tensor.assign(4, 1.0);
    w.append_sample(s);
  }
  const io::RunFileReader r(path);
  EXPECT_FALSE(r.contents().velocity);
  EXPECT_TRUE(r.contents().displacement);
  EXPECT_FALSE(r.contents().time);
  const io::Frame f = r.frame(0);
  EXPECT_TRUE(f.velocity.empty());
  EXPECT_EQ(f.displacement, frame(2, 1, io::RunContents::aqs()).displacement);
  EXPECT_TRUE(std::isnan(f.time));
  EXPECT_TRUE(std::isnan(r.samples().at(0).time));
  const std::string message = io_error_of([&] { r.require(io::RunContents::md(), "the md spectrum"); });
  EXPECT_NE(message.find("/particles/all/velocity"), std::string::npos) << message;
  EXPECT_NE(message.find("aqs"), std::string::npos) << message;
  EXPECT_EQ(io_error_of([&] { r.require(io::RunContents::aqs(), "x"); }), "");
}

TEST_F(RunContract, OtherMajorFormatVersionsAreRefused) {
  const fs::path path = file("run.h5");
  { io::RunFileWriter::create(path, header(3, io::RunContents::md(), "md"), false); }
  EXPECT_EQ(io_error_of([&] { io::RunFileReader r(path); }), "");
  for (const char* version : {"1", "3.0"}) {
    {
      io::h5::File f = io::h5::open_file(path, true);
      H5Adelete(io::h5::open_group(f, "/granflow"), "format_version");
      io::h5::write_attribute(io::h5::open_group(f, "/granflow"), "format_version", std::string(version));
    }
    const std::string message = io_error_of([&] { io::RunFileReader r(path); });
    EXPECT_NE(message.find(version), std::string::npos) << message;
    EXPECT_NE(message.find(std::string(version) == "1" ? "older" : "newer"), std::string::npos) << message;
  }
}

TEST_F(RunContract, ResumesAreRecordedAndTablesTruncatedToTheCheckpoint) {
  const fs::path path = file("run.h5");
  {
    io::RunFileWriter w = io::RunFileWriter::create(path, header(3, io::RunContents::aqs(), "aqs"), false);
    for (int k = 0; k < 5; ++k) {
      io::TableRow row;
      row.counts.push_back({"step", k});
      row.values.push_back({"energy_drop", {0.5 * k}, {}, "k_s length^2"});
      row.values.push_back({"field", std::vector<double>(kN * 3, double(k)), {hsize_t(kN), 3}, ""});
      w.append_table_row("events", row);
    }
    EXPECT_EQ(w.table_rows().at(0).second, 5);
  }
  io::Checkpoint at;
  at.table_rows = {{"events", 3}};
  io::ResumeRecord record{"2026-12-15T00:00:00Z", "granflow aqs --resume", 2};
  {
    io::RunFileWriter w = io::RunFileWriter::reopen(path, at, record);
    io::TableRow row;
    row.counts.push_back({"step", 9});
    row.values.push_back({"energy_drop", {9.0}, {}, ""});
    row.values.push_back({"field", std::vector<double>(kN * 3, 9.0), {hsize_t(kN), 3}, ""});
    w.append_table_row("events", row);
  }
  const io::RunFileReader r(path);
  EXPECT_EQ(r.table_counts("events", "step"), (std::vector<std::int64_t>{0, 1, 2, 9}));
  EXPECT_EQ(r.table_column("events", "energy_drop"), (std::vector<double>{0.0, 0.5, 1.0, 9.0}));
  EXPECT_EQ(r.table_rows_of("events", "field", 3, 1), std::vector<double>(kN * 3, 9.0));
  const auto resumes = r.resumes();
  ASSERT_EQ(resumes.size(), 1u);
  EXPECT_EQ(resumes[0].command_line, record.command_line);
  EXPECT_EQ(resumes[0].time, record.time);
  EXPECT_EQ(resumes[0].threads, 2);
  EXPECT_NE(io_error_of([&] { r.table_column("events", "nope"); }).find("/granflow/events/nope"), std::string::npos);
}

io::Checkpoint small_checkpoint() {
  io::Checkpoint c;
  c.dimension = 2;
  c.box_length = 5.0;
  c.tag = {2, 0, 1};
  c.species = {0, 1, 0};
  c.radius = {0.5, 0.7, 0.5};
  c.position = {1, 1, 2, 2, 3, 3};
  c.velocity = c.position;
  c.force = c.position;
  c.build_position = c.position;
  return c;
}

TEST_F(RunContract, DamagedCheckpointsAreRefusedByName) {
  const fs::path path = file("c.h5");
  io::write_checkpoint(path, small_checkpoint());
  EXPECT_EQ(io::read_checkpoint(path).tag, small_checkpoint().tag);
  struct Damage {
    const char* why;
    void (*edit)(io::Checkpoint&);
  };
  const Damage damages[] = {
      {"tags",
       [](io::Checkpoint& c) {
         c.tag = {0, 0, 1};
       }},
      {"species",
       [](io::Checkpoint& c) {
         c.species = {0, 1};
       }},
      {"position", [](io::Checkpoint& c) { c.position.resize(4); }},
      {"radius", [](io::Checkpoint& c) { c.radius[1] = -1; }},
      {"species", [](io::Checkpoint& c) { c.species[0] = 7; }},
  };
  for (const Damage& d : damages) {
    io::Checkpoint c = small_checkpoint();
    d.edit(c);
    write_checkpoint(path, c);
    const std::string message = io_error_of([&] { io::read_checkpoint(path); });
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(d.why), std::string::npos) << message;
    EXPECT_NE(message.find("damaged or was edited"), std::string::npos) << message;
  }
}

// The file stores tags as 64-bit and species as 32-bit integers; the engine
// holds them narrower, and a stored value outside that is refused, not cut.
TEST_F(RunContract, StoredIntegersOutsideTheEnginesTypesAreRefused) {
  const fs::path path = file("c.h5");
  const auto overwrite = [&](const std::string& field, auto values) {
    io::write_checkpoint(path, small_checkpoint());
    const io::h5::File f = io::h5::open_file(path, /*writable=*/true);
    const io::h5::Dataset d = io::h5::open_dataset(f, std::string(io::kCheckpointGroup) + "/" + field);
    using T = typename decltype(values)::value_type;
    ASSERT_GE(H5Dwrite(d, io::h5::memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  };
  overwrite("tag", std::vector<std::int64_t>{2, -1, 1});
  EXPECT_NE(io_error_of([&] { io::read_checkpoint(path); }).find("tag -1 at index 1 is out of range"),
            std::string::npos);
  overwrite("tag", std::vector<std::int64_t>{2, 0, std::int64_t(1) << 32});
  EXPECT_NE(io_error_of([&] { io::read_checkpoint(path); }).find("tag 4294967296 at index 2"), std::string::npos);
  overwrite("species", std::vector<int>{0, 256, 0});
  EXPECT_NE(io_error_of([&] { io::read_checkpoint(path); }).find("species 256 at index 1"), std::string::npos);
}

}  // namespace
}  // namespace granflow
