// Extended XYZ and LAMMPS data I/O: exact round trips, hand-written inputs,
// and one IoError (naming the file) per kind of malformed input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "io/lammps_data.hpp"
#include "io/xyz.hpp"

namespace fs = std::filesystem;
using namespace granflow;

namespace {

fs::path data_dir() {
#ifdef GRANFLOW_TEST_DATA
  return GRANFLOW_TEST_DATA;
#else
  return fs::path(__FILE__).parent_path().parent_path() / "data";  // standalone build
#endif
}

// A file in a per-process temporary folder, removed when the test ends.
struct TempFile {
  fs::path path;
  TempFile(const std::string& name, const std::string& content) {
    const fs::path dir = fs::temp_directory_path() / ("granflow_test_text_io_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    path = dir / name;
    std::ofstream(path) << content;
  }
  ~TempFile() {
    std::error_code ignored;
    fs::remove(path, ignored);
    fs::remove(path.parent_path(), ignored);  // only succeeds once empty
  }
};

// The IoError message of `call`, or a marker when it did not throw IoError.
std::string io_error_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const io::IoError& e) {
    return e.what();
  }
  return "<no IoError thrown>";
}

void expect_mentions(const std::string& message, const std::string& text) {
  EXPECT_NE(message.find(text), std::string::npos) << "message: " << message << "\nexpected to contain: " << text;
}

// Header and frame with awkward doubles (full 17-digit mantissas, tiny and huge).
struct Snapshot {
  io::RunHeader header;
  io::Frame frame;
};

Snapshot random_snapshot(int d, std::size_t n) {
  std::mt19937_64 rng(12345 + d);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1e-3);
  Snapshot s;
  s.header.dimension = d;
  s.header.box_length = 7.0 + unit(rng);
  for (std::size_t i = 0; i < n; ++i) {
    s.header.species.push_back(static_cast<int>(i % 3 == 0));
    s.header.radius.push_back(i % 3 == 0 ? 0.7 : 0.5);
    for (int a = 0; a < d; ++a) {
      s.frame.position.push_back((3 * unit(rng) - 1) * s.header.box_length);
      s.frame.velocity.push_back(gauss(rng));
    }
  }
  s.frame.velocity[0] = 1e-300;
  s.frame.velocity[1] = -0.0;
  s.frame.velocity[2] = 5e-324;  // subnormal
  s.frame.position[1] = 1e20;
  s.frame.step = 1234567890123;
  s.frame.time = 98765.4321 * unit(rng);
  s.frame.strain = 3.0 + unit(rng);
  s.frame.lees_edwards_offset = -0.3 * s.header.box_length * unit(rng);
  return s;
}

io::InitialState round_trip(const Snapshot& s, std::string* text) {
  std::ostringstream out;
  write_xyz(out, s.header, s.frame);
  *text = out.str();
  const TempFile file("round_trip.xyz", *text);
  return io::read_xyz(file.path, s.header.dimension);
}

void expect_same_state(const Snapshot& s, const io::InitialState& r) {
  EXPECT_EQ(r.dimension, s.header.dimension);
  EXPECT_EQ(r.box_length, s.header.box_length);
  EXPECT_EQ(r.lees_edwards_offset, s.frame.lees_edwards_offset);
  EXPECT_EQ(r.strain, s.frame.lees_edwards_offset / s.header.box_length);
  EXPECT_EQ(r.position, s.frame.position);
  EXPECT_EQ(r.velocity, s.frame.velocity);
  EXPECT_EQ(r.radius, s.header.radius);
  EXPECT_EQ(r.species, s.header.species);
}

}  // namespace

// ------------------------------------------------------------------ xyz

TEST(XyzRoundTrip, ExactIn3D) {
  const Snapshot s = random_snapshot(3, 60);
  std::string text;
  const io::InitialState r = round_trip(s, &text);
  expect_same_state(s, r);
  expect_mentions(text, "pbc=\"T T T\"");
  expect_mentions(text, "Step=1234567890123");
}

TEST(XyzRoundTrip, ExactIn2D) {
  const Snapshot s = random_snapshot(2, 40);
  std::string text;
  const io::InitialState r = round_trip(s, &text);
  expect_same_state(s, r);
  expect_mentions(text, "pbc=\"T T F\"");
  expect_mentions(text, " 0 0 1\"");  // third lattice vector
  // Every particle line has 8 columns with z = 0 and vz = 0.
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto tokens = io::text_io::split_whitespace(line);
    ASSERT_EQ(tokens.size(), 8u) << line;
    EXPECT_EQ(tokens[3], "0") << line;
    EXPECT_EQ(tokens[6], "0") << line;
  }
}

TEST(XyzWrite, RejectsSizeMismatch) {
  Snapshot s = random_snapshot(3, 5);
  s.frame.velocity.pop_back();
  std::ostringstream out;
  expect_mentions(io_error_of([&] { io::write_xyz(out, s.header, s.frame); }), "velocity");
}

TEST(XyzRead, ColumnsInAnyOrder) {
  const io::InitialState r = io::read_xyz(data_dir() / "reordered.xyz", 3);
  EXPECT_EQ(r.box_length, 5.0);
  EXPECT_EQ(r.lees_edwards_offset, -1.5);
  EXPECT_EQ(r.strain, -0.3);
  EXPECT_EQ(r.position, (std::vector<double>{1.0, 2.0, 3.0, 4.0, -1.0, 6.0, 0.5, 0.5, 0.5}));
  EXPECT_EQ(r.velocity, (std::vector<double>{0.1, 0.2, 0.3, -0.1, -0.2, -0.3, 0, 0, 0}));
  EXPECT_EQ(r.radius, (std::vector<double>{0.7, 0.5, 0.5}));
  EXPECT_EQ(r.species, (std::vector<int>{1, 0, 0}));
}

TEST(XyzRead, SpeciesFromRadiusAndZeroVelocityWhenAbsent) {
  const TempFile file("minimal.xyz",
                      "3\n"
                      "Lattice=\"4 0 0 0.5 4 0 0 0 1\" Properties=pos:R:2:radius:R:1\n"
                      "1 2 0.7\n"
                      "3 1 0.5\n"
                      "0.25 0.5 0.7\n");
  const io::InitialState r = io::read_xyz(file.path, 2);
  EXPECT_EQ(r.dimension, 2);
  EXPECT_EQ(r.box_length, 4.0);
  EXPECT_EQ(r.lees_edwards_offset, 0.5);
  EXPECT_EQ(r.position, (std::vector<double>{1, 2, 3, 1, 0.25, 0.5}));
  EXPECT_EQ(r.velocity, std::vector<double>(6, 0.0));
  EXPECT_EQ(r.species, (std::vector<int>{1, 0, 1}));
}

namespace {

// One malformed input, the reader it goes to, and a phrase its message must hold.
struct BadInput {
  std::string name;  // also the file name and the test name
  std::string content;
  int dimension;
  std::string reason;
};

std::ostream& operator<<(std::ostream& os, const BadInput& bad) { return os << bad.name; }

std::string xyz(const std::string& count, const std::string& comment, const std::string& rows) {
  return count + "\n" + comment + "\n" + rows;
}

const std::string kProps = "Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1";
const std::string kGood = "Lattice=\"4 0 0 1 4 0 0 0 4\" " + kProps;
const std::string kRows = "S 1 1 1 0 0 0 0.5\nL 2 2 2 0 0 0 0.7\n";

const BadInput kBadXyz[] = {
    {"count_not_integer", xyz("two", kGood, kRows), 3, "particle count 'two'"},
    {"count_extra_token", xyz("2 atoms", kGood, kRows), 3, "just the particle count"},
    {"too_few_lines", xyz("3", kGood, kRows), 3, "ends after 2 particle lines"},
    {"too_many_lines", xyz("2", kGood, kRows + "S 3 3 3 0 0 0 0.5\n"), 3, "after the 2 particles"},
    {"one_particle", xyz("1", kGood, "S 1 1 1 0 0 0 0.5\n"), 3, "at least 2"},
    {"trailing_frame", xyz("2", kGood, kRows + "2\n"), 3, "single frame"},
    {"non_numeric", xyz("2", kGood, "S 1 x 1 0 0 0 0.5\nL 2 2 2 0 0 0 0.7\n"), 3, "'x'"},
    {"nan_value", xyz("2", kGood, "S 1 1 1 0 nan 0 0.5\nL 2 2 2 0 0 0 0.7\n"), 3, "finite"},
    {"inf_value", xyz("2", kGood, "S 1 1 1 0 0 0 0.5\nL 2 2 inf 0 0 0 0.7\n"), 3, "finite"},
    {"wrong_columns", xyz("2", kGood, "S 1 1 1 0 0 0.5\nL 2 2 2 0 0 0 0.7\n"), 3, "7 columns"},
    {"missing_lattice", xyz("2", kProps, kRows), 3, "missing Lattice"},
    {"lattice_not_cubic", xyz("2", "Lattice=\"4 0 0 1 4 0 0 0 5\" " + kProps, kRows), 3, "not a cubic box"},
    {"lattice_tilt_in_z", xyz("2", "Lattice=\"4 0 0 1 4 0.5 0 0 4\" " + kProps, kRows), 3, "not a cubic box"},
    {"lattice_rectangle_2d", xyz("2", "Lattice=\"4 0 0 1 3 0 0 0 1\" " + kProps, kRows), 2, "not a square box"},
    {"missing_pos", xyz("2", "Lattice=\"4 0 0 1 4 0 0 0 4\" Properties=radius:R:1", "0.5\n0.7\n"), 3,
     "must include pos"},
    {"missing_radius", xyz("2", "Lattice=\"4 0 0 1 4 0 0 0 4\" Properties=pos:R:3", "1 1 1\n2 2 2\n"), 3,
     "must include pos"},
    {"bad_species_label", xyz("2", kGood, "S 1 1 1 0 0 0 0.5\nXe 2 2 2 0 0 0 0.7\n"), 3, "species 'Xe'"},
    {"species_radius_swapped", xyz("2", kGood, "L 1 1 1 0 0 0 0.5\nS 2 2 2 0 0 0 0.7\n"), 3, "S to be the smaller"},
    {"three_radii",
     xyz("3", "Lattice=\"4 0 0 1 4 0 0 0 4\" Properties=pos:R:3:radius:R:1", "1 1 1 0.5\n2 2 2 0.6\n3 3 3 0.7\n"), 3,
     "3 distinct radii"},
    {"nonzero_z_in_2d",
     xyz("2", "Lattice=\"4 0 0 1 4 0 0 0 1\" " + kProps, "S 1 1 0.25 0 0 0 0.5\nL 2 2 0 0 0 0 0.7\n"), 2,
     "needs z = 0"},
    {"pos_width_2_in_3d", xyz("2", "Lattice=\"4 0 0 1 4 0 0 0 4\" Properties=pos:R:2:radius:R:1", "1 1 0.5\n2 2 0.7\n"),
     3, "pos:R:2"},
    {"offset_key_disagrees", xyz("2", kGood + " LeesEdwardsOffset=2", kRows), 3, "disagrees"},
    {"not_periodic", xyz("2", kGood + " pbc=\"T F T\"", kRows), 3, "pbc"},
};

}  // namespace

class XyzRejects : public ::testing::TestWithParam<BadInput> {};

TEST_P(XyzRejects, WithIoErrorNamingTheFile) {
  const BadInput& bad = GetParam();
  const TempFile file(bad.name + ".xyz", bad.content);
  const std::string message = io_error_of([&] { io::read_xyz(file.path, bad.dimension); });
  expect_mentions(message, file.path.string());
  expect_mentions(message, bad.reason);
}

INSTANTIATE_TEST_SUITE_P(Cases, XyzRejects, ::testing::ValuesIn(kBadXyz),
                         [](const auto& info) { return info.param.name; });

TEST(XyzRead, MissingFileNamesTheFile) {
  const std::string message = io_error_of([] { io::read_xyz("/nonexistent/state.xyz", 3); });
  expect_mentions(message, "/nonexistent/state.xyz");
}

// ------------------------------------------------------------------ LAMMPS

TEST(LammpsData, TinyFileExact) {
  const io::InitialState r = io::read_lammps_data(data_dir() / "tiny_sphere.data", 3);
  EXPECT_EQ(r.dimension, 3);
  EXPECT_EQ(r.box_length, 4.0);
  EXPECT_EQ(r.lees_edwards_offset, 1.25);
  EXPECT_EQ(r.strain, 0.3125);
  // Sorted by id (2, 5, 7, 10), shifted by the origin (-1.5, 0.5, -2).
  EXPECT_EQ(r.position, (std::vector<double>{0.25, 3.75, 3.5, 5.0, 2.0, 1.5, 1.75, 1.0, 0.25, 3.5, 0.25, 2.0}));
  EXPECT_EQ(r.velocity, (std::vector<double>{1.5, -2.25, 0.75, 0, 0, 0, -0.375, 0.0625, 1e-3, 0.125, -0.5, 0.25}));
  EXPECT_EQ(r.radius, (std::vector<double>{0.5, 0.7, 0.7, 0.5}));
  EXPECT_EQ(r.species, (std::vector<int>{0, 1, 1, 0}));
}

namespace {

std::string data_file(const std::string& header, const std::string& atoms, const std::string& rest = "") {
  return "title line\n\n" + header + "\nAtoms # sphere\n\n" + atoms + rest;
}

const std::string kHeader2 = "2 atoms\n1 atom types\n0 3 xlo xhi\n0 3 ylo yhi\n0 3 zlo zhi\n";
const std::string kAtoms2 = "1 1 1 1 0.5 0.5 0.5\n2 1 1.4 1 1.5 1.5 1.5\n";

}  // namespace

TEST(LammpsData, TwoDimensionalDropsZ) {
  const TempFile file("disks.data", data_file("3 atoms\n2 atom types\n1 5 xlo xhi\n-1 3 ylo yhi\n"
                                              "-0.5 0.5 zlo zhi\n-2 0 0 xy xz yz\n",
                                              "3 1 1 1 1.5 0 0\n1 2 1.4 1 2 -0.5 0\n2 1 1 1 4.5 2 0\n",
                                              "\nVelocities\n\n2 0.5 0.25 0\n3 -1 1 0\n1 2 4 0\n"));
  const io::InitialState r = io::read_lammps_data(file.path, 2);
  EXPECT_EQ(r.dimension, 2);
  EXPECT_EQ(r.box_length, 4.0);
  EXPECT_EQ(r.lees_edwards_offset, -2.0);
  EXPECT_EQ(r.position, (std::vector<double>{1, 0.5, 3.5, 3, 0.5, 1}));
  EXPECT_EQ(r.velocity, (std::vector<double>{2, 4, 0.5, 0.25, -1, 1}));
  EXPECT_EQ(r.species, (std::vector<int>{1, 0, 0}));
}

TEST(LammpsData, NoVelocitiesMeansZero) {
  const TempFile file("novel.data", data_file(kHeader2, kAtoms2));
  const io::InitialState r = io::read_lammps_data(file.path, 3);
  EXPECT_EQ(r.velocity, std::vector<double>(6, 0.0));
  EXPECT_EQ(r.lees_edwards_offset, 0.0);
  EXPECT_EQ(r.species, (std::vector<int>{0, 1}));
}

// A state LAMMPS wrote (tests/data/lammps/in.small_state.lmp): ids out of
// order, a tilt, the density column, a Velocities section.
TEST(LammpsData, RealShearedState) {
  const fs::path file = fs::path(GRANFLOW_TEST_DATA) / "lammps" / "state_N256_phi0.66.data";
  const io::InitialState r = io::read_lammps_data(file, 3);
  ASSERT_EQ(r.radius.size(), 256u);
  EXPECT_EQ(r.position.size(), 3u * 256);
  EXPECT_EQ(r.box_length, 7.2443623613183);
  EXPECT_EQ(r.lees_edwards_offset, 2.174597921589519);
  EXPECT_EQ(r.strain, 2.174597921589519 / 7.2443623613183);
  EXPECT_EQ(std::count(r.radius.begin(), r.radius.end(), 0.5), 128);
  EXPECT_EQ(std::count(r.radius.begin(), r.radius.end(), 0.7), 128);
  EXPECT_EQ(std::count(r.species.begin(), r.species.end(), 1), 128);
  for (std::size_t i = 0; i < r.radius.size(); ++i) ASSERT_EQ(r.species[i], r.radius[i] == 0.7 ? 1 : 0) << i;
  // Atom id 1 (line 225 of the Atoms section) and its Velocities line.
  EXPECT_EQ(r.position[0], 4.669459809282596);
  EXPECT_EQ(r.position[1], 6.658725947874685);
  EXPECT_EQ(r.velocity[0], 0.014151552908869637);
  EXPECT_EQ(r.velocity[2], 0.009852807022065287);
}

namespace {

const BadInput kBadData[] = {
    {"atoms_columns", data_file(kHeader2, "1 1 1 1 0.5 0.5\n2 1 1.4 1 1.5 1.5 1.5\n"), 3,
     ":11: Atoms line has 6 columns, atom_style sphere needs 7 or 10"},
    {"not_cube", data_file("2 atoms\n1 atom types\n0 3 xlo xhi\n0 3 ylo yhi\n0 4 zlo zhi\n", kAtoms2), 3, "not a cube"},
    {"not_square_2d", data_file("2 atoms\n1 atom types\n0 3 xlo xhi\n0 3.1 ylo yhi\n", kAtoms2), 2, "not a square"},
    {"xz_tilt", data_file(kHeader2 + "0.5 0.25 0 xy xz yz\n", kAtoms2), 3, "xz = yz = 0"},
    {"too_few_atoms", data_file("3 atoms\n1 atom types\n0 3 xlo xhi\n0 3 ylo yhi\n0 3 zlo zhi\n", kAtoms2), 3,
     "Atoms section has 2 lines"},
    {"too_many_atoms", data_file(kHeader2, kAtoms2 + "3 1 1 1 1 1 1\n"), 3, "not a section keyword"},
    {"velocities_short", data_file(kHeader2, kAtoms2, "\nVelocities\n\n1 0 0 0\n"), 3,
     "Velocities section has 1 lines"},
    {"velocities_missing_id", data_file(kHeader2, kAtoms2, "\nVelocities\n\n1 0 0 0\n3 0 0 0\n"), 3,
     ":12: atom id 2 has no line in Velocities"},
    {"velocities_unknown_id",
     data_file(kHeader2, "3 1 1 1 0.5 0.5 0.5\n2 1 1.4 1 1.5 1.5 1.5\n", "\nVelocities\n\n1 0 0 0\n3 0 0 0\n"), 3,
     ":16: Velocities has atom id 1, which is not in Atoms"},
    {"duplicate_id", data_file(kHeader2, "1 1 1 1 0.5 0.5 0.5\n1 1 1.4 1 1.5 1.5 1.5\n"), 3, "appears twice"},
    {"type_out_of_range", data_file(kHeader2, "1 2 1 1 0.5 0.5 0.5\n2 1 1.4 1 1.5 1.5 1.5\n"), 3, "atom type '2'"},
    {"non_numeric", data_file(kHeader2, "1 1 1 1 0.5 abc 0.5\n2 1 1.4 1 1.5 1.5 1.5\n"), 3, "'abc'"},
    {"nan_coordinate", data_file(kHeader2, "1 1 1 1 0.5 0.5 nan\n2 1 1.4 1 1.5 1.5 1.5\n"), 3, "finite"},
    {"unknown_header", data_file(kHeader2 + "7 widgets\n", kAtoms2), 3, "unknown header line"},
    {"unknown_section", data_file(kHeader2, kAtoms2, "\nGadgets\n\n1 2\n"), 3, "not a section keyword"},
    {"no_atoms_section", "title\n\n" + kHeader2 + "\nMasses\n\n1 1.0\n", 3, "no Atoms section"},
    {"one_atom", data_file("1 atoms\n1 atom types\n0 3 xlo xhi\n0 3 ylo yhi\n0 3 zlo zhi\n", "1 1 1 1 0.5 0.5 0.5\n"),
     3, "at least 2"},
    {"other_atom_style", "title\n\n" + kHeader2 + "\nAtoms # atomic\n\n1 1 0 0 0\n2 1 1 1 1\n", 3,
     "expected atom_style sphere"},
    {"uneven_z_2d", data_file(kHeader2, kAtoms2), 2, "all z equal"},
    {"nonzero_vz_2d",
     data_file(kHeader2, "1 1 1 1 0.5 0.5 0\n2 1 1.4 1 1.5 1.5 0\n", "\nVelocities\n\n1 0 0 0\n2 0 0 0.5\n"), 2,
     "vz = 0"},
};

}  // namespace

class LammpsDataRejects : public ::testing::TestWithParam<BadInput> {};

TEST_P(LammpsDataRejects, WithIoErrorNamingTheFile) {
  const BadInput& bad = GetParam();
  const TempFile file(bad.name + ".data", bad.content);
  const std::string message = io_error_of([&] { io::read_lammps_data(file.path, bad.dimension); });
  expect_mentions(message, file.path.string());
  expect_mentions(message, bad.reason);
}

INSTANTIATE_TEST_SUITE_P(Cases, LammpsDataRejects, ::testing::ValuesIn(kBadData),
                         [](const auto& info) { return info.param.name; });
