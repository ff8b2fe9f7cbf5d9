// The event catalogue's HDF5 round trip, and events loaded from run files
// of both routes: an AQS file laid out as the AQS driver's schema (written
// here through io/h5.hpp) and an MD run file written by RunFileWriter.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "avalanche/event_catalogue.hpp"
#include "avalanche/run_events.hpp"
#include "io/h5.hpp"
#include "io/run_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace granflow::avalanche {
namespace {

namespace fs = std::filesystem;

class RunEventsTest : public test_support::TempDirTest {};

EventCatalogue sample_catalogue() {
  EventCatalogue e;
  e.step = {3, 7, 12};
  e.strain = {0.9, 1.2, 1.5};
  e.energy_drop = {0.1, 2.5, 0.03};
  e.stress_drop = {0.01, -0.002, 0.004};
  e.duration = {std::nan(""), std::nan(""), std::nan("")};
  e.strain_span = e.duration;
  e.moved_particles = {4, 100, 2};
  e.participation_ratio = {0.1, 0.5, 0.02};
  e.radius_of_gyration = {1.0, 3.0, 0.5};
  return e;
}

void expect_same(const EventCatalogue& a, const EventCatalogue& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_EQ(a.energy_drop, b.energy_drop);
  EXPECT_EQ(a.stress_drop, b.stress_drop);
  EXPECT_EQ(a.moved_particles, b.moved_particles);
  EXPECT_EQ(a.participation_ratio, b.participation_ratio);
  EXPECT_EQ(a.radius_of_gyration, b.radius_of_gyration);
  ASSERT_EQ(a.duration.size(), b.duration.size());
  for (std::size_t i = 0; i < a.duration.size(); ++i) {
    EXPECT_EQ(std::isnan(a.duration[i]), std::isnan(b.duration[i]));
    if (!std::isnan(a.duration[i])) {
      EXPECT_EQ(a.duration[i], b.duration[i]);
    }
  }
}

TEST_F(RunEventsTest, CatalogueRoundTrip) {
  EventCatalogue e = sample_catalogue();
  e.duration = {0.5, 1.0, 2.0};
  {
    io::h5::File f = io::h5::create_file(file("c.h5"), false);
    write_catalogue(f, "/some/catalogue", e);
  }
  const io::h5::File f = io::h5::open_file(file("c.h5"), false);
  expect_same(read_catalogue(f, "/some/catalogue"), e);
  EXPECT_EQ(io::h5::read_attribute<std::string>(io::h5::open_dataset(f, "/some/catalogue/energy_drop"), "unit"),
            "k_s (2 R_S)^2");
  EXPECT_THROW(read_catalogue(f, "/nothing"), io::IoError);
}

TEST_F(RunEventsTest, InconsistentCatalogueIsRefused) {
  EventCatalogue e = sample_catalogue();
  e.strain.pop_back();
  io::h5::File f = io::h5::create_file(file("bad.h5"), false);
  EXPECT_THROW(write_catalogue(f, "/c", e), std::invalid_argument);
}

// The minimum of a run file fssa reads, plus the AQS events group.
void write_aqs_file(const fs::path& path, const EventCatalogue& e, int d, double L, bool with_events = true) {
  io::h5::File f = io::h5::create_file(path, false);
  const io::h5::Group box = io::h5::create_group(f, "/particles/all/box");
  io::h5::write_attribute(box, "dimension", d);
  io::h5::write_dataset(f, "/particles/all/radius", {4}, std::vector<double>{0.5, 0.7, 0.5, 0.7});
  io::h5::write_attribute(io::h5::create_group(f, "/granflow/provenance"), "mode", std::string("aqs"));
  io::h5::write_attribute(io::h5::open_group(f, "/granflow"), "box_length", L);
  if (!with_events) return;
  const io::h5::Group ev = io::h5::create_group(f, "/granflow/events");
  const hsize_t n = e.size();
  io::h5::write_dataset(ev, "step", {n}, e.step);
  io::h5::write_dataset(ev, "strain", {n}, e.strain);
  io::h5::write_dataset(ev, "energy_drop", {n}, e.energy_drop);
  io::h5::write_dataset(ev, "stress_drop", {n}, e.stress_drop);
  io::h5::write_dataset(ev, "moved_particles", {n}, e.moved_particles);
  io::h5::write_dataset(ev, "participation_ratio", {n}, e.participation_ratio);
  io::h5::write_dataset(ev, "radius_of_gyration", {n}, e.radius_of_gyration);
}

TEST_F(RunEventsTest, AqsEventsAreReadFromTheRunFile) {
  const EventCatalogue e = sample_catalogue();
  write_aqs_file(file("aqs.h5"), e, 2, 12.5);
  const RunEvents all = load_run_events(file("aqs.h5"), LoadOptions{.steady_strain = 0.0});
  EXPECT_EQ(all.route, "aqs");
  EXPECT_EQ(all.dimension, 2);
  EXPECT_EQ(all.box_length, 12.5);
  EXPECT_EQ(all.particles, 4);
  expect_same(all.events, e);  // duration/strain_span absent: NaN
  // Steady state: only strain > 1 by default (the first event is at 0.9).
  const RunEvents steady = load_run_events(file("aqs.h5"), LoadOptions{});
  ASSERT_EQ(steady.events.size(), 2u);
  EXPECT_EQ(steady.events.step, (std::vector<std::int64_t>{7, 12}));
}

TEST_F(RunEventsTest, AqsFileErrorsNameTheFile) {
  write_aqs_file(file("noevents.h5"), {}, 3, 10, false);
  try {
    load_run_events(file("noevents.h5"), {});
    FAIL() << "no exception";
  } catch (const io::IoError& err) {
    EXPECT_NE(std::string(err.what()).find("noevents.h5"), std::string::npos);
    EXPECT_NE(std::string(err.what()).find("/granflow/events"), std::string::npos);
  }
  EventCatalogue e = sample_catalogue();
  write_aqs_file(file("short.h5"), e, 3, 10);
  {
    io::h5::File f = io::h5::open_file(file("short.h5"), true);
    H5Ldelete(f, "/granflow/events/stress_drop", H5P_DEFAULT);
    io::h5::write_dataset(f, "/granflow/events/stress_drop", {2}, std::vector<double>{1, 2});
  }
  EXPECT_THROW(load_run_events(file("short.h5"), {}), io::IoError);
  EXPECT_THROW(load_run_events(file("missing.h5"), {}), io::IoError);
}

TEST_F(RunEventsTest, MdDropsComeFromTheSeries) {
  io::RunHeader h;
  h.dimension = 3;
  h.box_length = 9.0;
  h.species = {0, 1};
  h.radius = {0.5, 0.7};
  h.mode = "md";
  {
    io::RunFileWriter w = io::RunFileWriter::create(file("md.h5"), h, false);
    // U ramps up by 0.01 per sample, with drops of 0.4 at sample 120 (over
    // two samples) and 0.2 at sample 150; strain 0.01 per sample.
    double u = 1, sigma = 0.1;
    for (int i = 0; i < 200; ++i) {
      if (i == 121 || i == 122)
        u -= 0.2, sigma -= 0.01;
      else if (i == 151)
        u -= 0.2, sigma -= 0.005;
      else if (i == 31)
        u -= 0.3;  // before the steady state: not counted
      else if (i > 0)
        u += 0.01, sigma += 0.0001;
      io::Sample s;
      s.step = 10 * i;
      s.time = 0.1 * i;
      s.strain = 0.01 * i;
      s.observables.potential_energy = u;
      s.observables.shear_stress = sigma;
      s.observables.pressure_tensor.assign(9, 0.0);
      w.append_sample(s);
    }
  }
  const RunEvents r = load_run_events(file("md.h5"), LoadOptions{});
  EXPECT_EQ(r.route, "md");
  EXPECT_EQ(r.box_length, 9.0);
  EXPECT_NEAR(r.threshold, 8 * 0.01, 1e-12);  // median |dU| = the ramp step
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events.step, (std::vector<std::int64_t>{1200, 1500}));
  EXPECT_NEAR(r.events.energy_drop[0], 0.4, 1e-12);
  EXPECT_NEAR(r.events.stress_drop[0], 0.02, 1e-12);
  EXPECT_NEAR(r.events.duration[0], 0.2, 1e-12);
  EXPECT_NEAR(r.events.energy_drop[1], 0.2, 1e-12);
  EXPECT_NEAR(r.events.strain_span[1], 0.01, 1e-12);
  // The 0.3 drop at strain 0.3 is there once the steady-state cut is lowered.
  EXPECT_EQ(load_run_events(file("md.h5"), LoadOptions{.steady_strain = 0.0}).events.size(), 3u);
}

}  // namespace
}  // namespace granflow::avalanche
