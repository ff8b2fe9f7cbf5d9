// Reading LAMMPS text dumps (`dump custom`), one frame at a time.
//
// A frame is the block ITEM: TIMESTEP, [ITEM: UNITS, ITEM: TIME,]
// ITEM: NUMBER OF ATOMS, ITEM: BOX BOUNDS [xy xz yz] b b b (three lines of
// bounds, with the tilt factors for a triclinic box) and ITEM: ATOMS with
// its columns. The reader needs the columns id, x y [z] | xs ys [zs] |
// xu yu [zu], vx vy [vz] and radius | diameter (type and any other column
// are read past), refuses a non-periodic boundary along x or y (and z in
// 3D), an atom count that changes between frames and ids that differ from
// the first frame's, naming the file and line.
#pragma once
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/io_error.hpp"

namespace granflow::io {

struct DumpFrame {
  std::int64_t step = 0;
  std::size_t line = 0;           // line of its ITEM: TIMESTEP (1-based)
  double lo[3] = {0, 0, 0};       // box origin (xlo, ylo, zlo), tilt corrected
  double length[3] = {0, 0, 0};   // xhi - xlo, yhi - ylo, zhi - zlo
  double xy = 0, xz = 0, yz = 0;  // tilt factors (0 for an orthogonal box)
  bool triclinic = false;
  std::vector<std::int64_t> id;  // ascending
  std::vector<int> type;         // 0 when the dump has no type column
  std::vector<double> position;  // N x 3, Cartesian, as in the dump (unscaled; not wrapped)
  std::vector<double> velocity;  // N x 3 (vz = 0 when the dump has none)
  std::vector<double> radius;    // N
};

class LammpsDumpReader {
 public:
  // dimension 2 or 3: which position and velocity columns are needed.
  LammpsDumpReader(const std::filesystem::path& file, int dimension);

  // The next frame, or false at the end of the file. Throws IoError
  // "file:line: what" for a malformed or incomplete frame.
  bool next(DumpFrame& frame);

  const std::filesystem::path& path() const { return file_; }
  std::size_t frames_read() const { return frames_; }
  // How the positions were given ("x", "xs" or "xu") and the radius ("radius" or "diameter").
  const std::string& position_columns() const { return position_kind_; }
  const std::string& radius_column() const { return radius_kind_; }
  const std::string& units() const { return units_; }  // ITEM: UNITS when present, else empty

 private:
  bool line(std::string& out);  // the next line, or false at the end
  [[noreturn]] void fail(std::size_t line, const std::string& what) const;

  std::filesystem::path file_;
  int dimension_ = 3;
  std::ifstream in_;
  std::size_t number_ = 0;
  std::size_t frames_ = 0;
  std::vector<std::int64_t> first_ids_;
  std::string position_kind_, radius_kind_, units_;
};

// True when the first line of the file is "ITEM: TIMESTEP": a text dump.
bool looks_like_lammps_dump(const std::filesystem::path& file);

}  // namespace granflow::io
