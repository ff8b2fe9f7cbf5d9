// The readers of `granflow import lammps` on the dumps and logs LAMMPS wrote
// (tests/data/lammps/in.sheared_dump.lmp) and on small hand-made inputs:
// the dump's numbers as read, scaled positions, the tilt and the flip, the
// log's version, commands and thermo blocks, fix print series, SHA-256, and
// one IoError naming file and line per kind of bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/lammps_dump.hpp"
#include "io/lammps_log.hpp"
#include "io/sha256.hpp"

namespace fs = std::filesystem;
using namespace granflow;

namespace {

fs::path lammps_dir() {
#ifdef GRANFLOW_TEST_DATA
  return fs::path(GRANFLOW_TEST_DATA) / "lammps";
#else
  return fs::path(__FILE__).parent_path().parent_path() / "data" / "lammps";
#endif
}

struct TempFile {
  fs::path path;
  TempFile(const std::string& name, const std::string& content) {
    const fs::path dir = fs::temp_directory_path() / ("granflow_test_lammps_import_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    path = dir / name;
    std::ofstream(path) << content;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path, ec);
  }
};

// The message of the IoError that f throws ("" when none).
template <class F>
std::string io_error(F&& f) {
  try {
    f();
  } catch (const io::IoError& e) {
    return e.what();
  }
  return "";
}

const char* kSmallDump =
    "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
    "-1 4 -1\n0 4 0\n-0.5 0.5 0\n"
    "ITEM: ATOMS id type xs ys vx vy diameter\n"
    "7 2 0.5 0.25 0.1 0.2 1.4\n3 1 0.25 0.5 -0.1 0 1\n";

}  // namespace

TEST(Sha256, FipsExamples) {
  EXPECT_EQ(io::sha256_of(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(io::sha256_of("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(io::sha256_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  const TempFile f("abc.txt", "abc");
  EXPECT_EQ(io::sha256_of_file(f.path), io::sha256_of("abc"));
}

TEST(LammpsDump, ReadsTheShippedThreeDimensionalDump) {
  const fs::path file = lammps_dir() / "sheared_3d.dump";
  io::LammpsDumpReader reader(file, 3);
  io::DumpFrame f;
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.step, 0);
  ASSERT_EQ(f.id.size(), 256u);
  for (std::size_t i = 0; i < f.id.size(); ++i) EXPECT_EQ(f.id[i], std::int64_t(i) + 1);
  // Atom 1's line as LAMMPS wrote it.
  EXPECT_EQ(f.position[0], 2.7637086780101416);
  EXPECT_EQ(f.position[1], 6.5296117507609628);
  EXPECT_EQ(f.velocity[2], 0.0031124826391605415);
  EXPECT_EQ(f.radius[0], 0.5);
  EXPECT_EQ(reader.position_columns(), "x");
  EXPECT_EQ(reader.radius_column(), "radius");
  EXPECT_TRUE(f.triclinic);
  EXPECT_EQ(f.xy, 0.0);
  const double L = f.length[0];
  EXPECT_DOUBLE_EQ(L, 7.2443623613183004);
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.step, 120);
  EXPECT_GT(f.xy, 0.3 * L);
  EXPECT_NEAR(f.length[0], L, 1e-14 * L);  // the cell inside the bounding box
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f.step, 240);
  EXPECT_LT(f.xy, -0.3 * L);  // flipped
  EXPECT_NEAR(f.length[0], L, 1e-14 * L);
  EXPECT_FALSE(reader.next(f));
  EXPECT_EQ(reader.frames_read(), 3u);
}

TEST(LammpsDump, ScaledPositionsDiameterAndIdOrder) {
  const TempFile f("small.dump", kSmallDump);
  io::LammpsDumpReader reader(f.path, 2);
  io::DumpFrame fr;
  ASSERT_TRUE(reader.next(fr));
  EXPECT_EQ(fr.id, (std::vector<std::int64_t>{3, 7}));
  // Bounding box x [-1, 4] with xy = -1: the cell is x in [0, 4].
  EXPECT_EQ(fr.lo[0], 0.0);
  EXPECT_EQ(fr.length[0], 4.0);
  EXPECT_EQ(fr.xy, -1.0);
  // id 3: xs 0.25, ys 0.5 -> x = 0.25 * 4 + 0.5 * (-1) = 0.5, y = 2.
  EXPECT_DOUBLE_EQ(fr.position[0], 0.5);
  EXPECT_DOUBLE_EQ(fr.position[1], 2.0);
  EXPECT_DOUBLE_EQ(fr.radius[0], 0.5);
  EXPECT_DOUBLE_EQ(fr.radius[1], 0.7);
  EXPECT_DOUBLE_EQ(fr.velocity[3], 0.1);
  EXPECT_EQ(fr.type[1], 2);
  EXPECT_FALSE(reader.next(fr));
}

TEST(LammpsDump, BadInputNamesFileAndLine) {
  const std::string base = kSmallDump;
  const auto error_of = [](const std::string& name, const std::string& text, int d = 2) {
    const TempFile f(name, text);
    return io_error([&] {
      io::LammpsDumpReader reader(f.path, d);
      io::DumpFrame fr;
      while (reader.next(fr)) {
      }
    });
  };
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  // No velocity columns: the ATOMS line (9) names them.
  std::string e = error_of("novel.dump", replaced(" vx vy", ""));
  EXPECT_NE(e.find("novel.dump:9:"), std::string::npos) << e;
  EXPECT_NE(e.find("vx, vy"), std::string::npos) << e;
  // No radius or diameter.
  e = error_of("norad.dump", replaced(" diameter", " mass"));
  EXPECT_NE(e.find("norad.dump:9:"), std::string::npos) << e;
  EXPECT_NE(e.find("radius or diameter"), std::string::npos) << e;
  // A non-periodic boundary along y (line 5).
  e = error_of("fixed.dump", replaced("pp pp pp", "pp fs pp"));
  EXPECT_NE(e.find("fixed.dump:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("not periodic"), std::string::npos) << e;
  // A second frame cut short: one of its two atoms is missing.
  e = error_of("cut.dump", base + base.substr(0, base.rfind("3 1 ")));
  EXPECT_NE(e.find("cut.dump:21:"), std::string::npos) << e;
  EXPECT_NE(e.find("incomplete"), std::string::npos) << e;
  // The atom count changes.
  std::string three = base + "ITEM: TIMESTEP\n6\nITEM: NUMBER OF ATOMS\n3\n";
  e = error_of("count.dump", three);
  EXPECT_NE(e.find("count.dump:15:"), std::string::npos) << e;
  EXPECT_NE(e.find("must not change"), std::string::npos) << e;
  // Other ids in a later frame.
  std::string other = base + replaced("7 2 ", "8 2 ");
  e = error_of("ids.dump", other);
  EXPECT_NE(e.find("ids.dump:20:"), std::string::npos) << e;
  // A row with a column missing.
  e = error_of("row.dump", replaced("3 1 0.25 0.5 -0.1 0 1", "3 1 0.25 0.5 -0.1 1"));
  EXPECT_NE(e.find("row.dump:11:"), std::string::npos) << e;
  // 3D needs z: the 2D dump read as 3D names zs and vz.
  e = error_of("flat.dump", base, 3);
  EXPECT_NE(e.find("zs"), std::string::npos) << e;
  EXPECT_NE(e.find("vz"), std::string::npos) << e;
}

TEST(LammpsLog, VersionCommandsAndThermoBlocks) {
  const io::LammpsLog log = io::read_lammps_log(lammps_dir() / "log.sheared_3d.lammps");
  EXPECT_EQ(log.version, "29 Sep 2021 - Update 2");
  ASSERT_TRUE(log.units && log.dimension && log.timestep && log.norm && log.erate);
  EXPECT_EQ(*log.units, "lj");
  EXPECT_EQ(*log.dimension, 3);
  EXPECT_DOUBLE_EQ(*log.timestep, 0.0447142514568299);
  EXPECT_FALSE(*log.norm);
  EXPECT_FALSE(log.normalised());
  EXPECT_NEAR(*log.erate, 1e-2 / 0.15953, 1e-4);  // gammadot t0 = 1e-2, t0 = eta = 0.15953
  ASSERT_EQ(log.blocks.size(), 3u);               // the quench and the two shear runs
  const io::ThermoBlock& b = log.blocks[1];
  EXPECT_EQ(b.columns,
            (std::vector<std::string>{"Step", "Time", "PotEng", "KinEng", "Press", "Pxy", "Lx", "Ly", "Xy"}));
  EXPECT_EQ(log.blocks[0].rows.size(), 101u);  // 2000 steps, thermo 20
  ASSERT_EQ(b.rows.size(), 13u);               // 120 steps, thermo 10
  EXPECT_EQ(b.rows.front()[0], 0);
  EXPECT_EQ(log.blocks[2].rows.front()[0], 120);
  EXPECT_GT(b.rows.back()[2], 0);  // the pair table's energy
  const io::LammpsLog log2 = io::read_lammps_log(lammps_dir() / "log.sheared_2d.lammps");
  EXPECT_EQ(*log2.dimension, 2);
  EXPECT_FALSE(log2.norm.has_value());
  EXPECT_TRUE(log2.normalised());  // lj's default
}

TEST(LammpsLog, CutShortWarningsAndNoThermo) {
  const TempFile cut("cut.log",
                     "LAMMPS (7 Feb 2024)\nunits metal\ntimestep ${dt}\ntimestep 0.002\nStep PotEng Pxy\n0 -1.5 2\n"
                     "WARNING: something (src/x.cpp:1)\n10 -1.6 3\n20 -1.7\n");
  const io::LammpsLog log = io::read_lammps_log(cut.path);
  EXPECT_EQ(log.version, "7 Feb 2024");
  EXPECT_EQ(*log.timestep, 0.002);
  EXPECT_FALSE(log.normalised());  // metal units
  ASSERT_EQ(log.blocks.size(), 1u);
  EXPECT_EQ(log.blocks[0].rows.size(), 2u);  // the cut row ends the block
  EXPECT_EQ(log.blocks[0].column("Pxy"), 2);
  const TempFile none("none.log", "LAMMPS (7 Feb 2024)\nunits lj\n");
  EXPECT_NE(io_error([&] { io::read_lammps_log(none.path); }).find("none.log: no thermo output"), std::string::npos);
}

TEST(FixPrint, TwoColumnsAndItsErrors) {
  const io::PrintSeries s = io::read_fix_print(lammps_dir() / "series_3d.txt");
  ASSERT_EQ(s.step.size(), 26u);  // steps 0..240 every 10, 120 twice (end and start of a run)
  EXPECT_EQ(s.step[12], 120);
  EXPECT_EQ(s.step[13], 120);
  EXPECT_EQ(s.line[0], 2u);  // after LAMMPS's title line
  const TempFile bad("bad.txt", "# Fix print output for fix x\n0 1.5\n10 1.5 2\n");
  const std::string e = io_error([&] { io::read_fix_print(bad.path); });
  EXPECT_NE(e.find("bad.txt:3:"), std::string::npos) << e;
}
