// Extended XYZ (OVITO) snapshots: one frame per file, Lees-Edwards box as a
// lattice tilted in xy.
#pragma once
#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_error.hpp"
#include "io/records.hpp"

namespace granflow::io {

// Writes one frame: line 1 = N, line 2 = Lattice/Properties/pbc/Time/Step/
// Strain/LeesEdwardsOffset, then "species x y z vx vy vz radius" per particle
// in tag order (species "S" or "L"); an aqs frame has its nonaffine
// displacement ("displacement:R:3") in place of the velocity. 2D is written as z = 0 with a3 = (0,0,1)
// and pbc="T T F". Doubles use the shortest round-trip form. Throws IoError
// if header and frame disagree in size or the stream fails.
void write_xyz(std::ostream& out, const RunHeader& header, const Frame& frame);

// Reads a single-frame extended XYZ file. Columns come from Properties (any
// order; pos and radius required; velo optional -> zero; species optional ->
// smaller radius is 0). The Lattice must be a cube/square of side L possibly
// tilted in xy: a1 = (L,0,0), a2 = (offset,L,0), a3 = (0,0,L) (2D: a3 = (0,0,c)).
// Positions are kept as read (the engine wraps). strain = offset / L.
InitialState read_xyz(const std::filesystem::path& file, int dimension);

// Parsing helpers shared by the text readers (xyz.cpp, lammps_data.cpp).
namespace text_io {

// Throws IoError "file:line: what" (or "file: what" when line == 0).
[[noreturn]] void fail(const std::filesystem::path& file, std::size_t line, std::string_view what);

// A whole text file in one buffer and its lines as views into it (trailing
// '\r' removed): one allocation for the text, 16 bytes per line, where a
// string per line cost about 130 (a million-particle data file has two
// million lines).
struct TextLines {
  std::vector<char> text;
  std::vector<std::string_view> lines;
};
TextLines read_lines(const std::filesystem::path& file);

// Readers support only 2D and 3D.
void check_dimension(const std::filesystem::path& file, int dimension);

std::vector<std::string_view> split_whitespace(std::string_view text);

// The whole token as a finite double / an integer; nullopt otherwise.
std::optional<double> parse_real(std::string_view token);
std::optional<long long> parse_integer(std::string_view token);

// Binary mixture from radii: the smaller radius is species 0, the larger 1.
// Throws if there are more than two distinct radii.
std::vector<int> species_from_radius(const std::vector<double>& radius, const std::filesystem::path& file);

}  // namespace text_io
}  // namespace granflow::io
