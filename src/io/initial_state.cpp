#include "io/initial_state.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <string>

#include "box.hpp"
#include "errors.hpp"
#include "io/checkpoint.hpp"
#include "io/io_error.hpp"
#include "io/lammps_data.hpp"
#include "io/run_file.hpp"
#include "io/xyz.hpp"

namespace granflow::io {
namespace {

bool is_hdf5(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && std::string(sig, 8) == "\x89HDF\r\n\x1a\n";
}

// An extended XYZ file starts with a bare particle count, or says so by its
// name or its Lattice/Properties line (then a bad count gets the XYZ
// reader's message, not the LAMMPS reader's).
bool looks_like_xyz(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".xyz" || ext == ".extxyz") return true;
  std::ifstream in(file);
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  if (second.find("Lattice=") != std::string::npos || second.find("Properties=") != std::string::npos) return true;
  const auto b = first.find_first_not_of(" \t");
  if (b == std::string::npos) return false;
  const auto e = first.find_last_not_of(" \t\r");
  return first.substr(b, e - b + 1).find_first_not_of("0123456789") == std::string::npos;
}

// wanted 0: the file's own dimension (a granflow file records it).
void check_dimension_of(const std::filesystem::path& file, int found, int wanted) {
  if (wanted != 0 && found != wanted)
    throw UsageError(
        fmt::format("system.dimension = {} but '{}' holds a {}D state; leave system.dimension unset to "
                    "take the file's",
                    wanted, file.string(), found));
}

InitialState from_checkpoint(const std::filesystem::path& file, int dimension) {
  const Checkpoint c = read_checkpoint(file);
  check_dimension_of(file, c.dimension, dimension);
  InitialState s;
  s.dimension = c.dimension;
  s.box_length = c.box_length;
  s.lees_edwards_offset = folded_offset(c.continuous_offset, c.box_length);
  s.strain = c.strain;
  const std::size_t n = c.tag.size(), d = std::size_t(c.dimension);
  s.position.resize(n * d);
  s.velocity.resize(n * d);
  s.radius.resize(n);
  s.species.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t t = std::size_t(c.tag[i]);
    s.radius[t] = c.radius[i];
    s.species[t] = c.species[i];
    for (std::size_t a = 0; a < d; ++a) {
      s.position[t * d + a] = c.position[i * d + a];
      s.velocity[t * d + a] = c.velocity[i * d + a];
    }
  }
  return s;
}

InitialState from_run_file(const std::filesystem::path& file, int dimension) {
  RunFileReader reader(file);
  const RunHeader h = reader.header();
  check_dimension_of(file, h.dimension, dimension);
  const Frame f = reader.frame(-1);
  InitialState s;
  s.dimension = h.dimension;
  s.box_length = h.box_length;
  s.lees_edwards_offset = f.lees_edwards_offset;
  s.strain = f.strain;
  s.position = f.position;
  // An aqs frame has no velocities: the state is at rest.
  s.velocity = f.velocity.empty() ? std::vector<double>(f.position.size(), 0.0) : f.velocity;
  s.radius = h.radius;
  s.species = h.species;
  return s;
}

// What the engine will assume of a state, checked where it is read: one
// radius, species, position and velocity per particle, finite numbers,
// positive radii, species 0 or 1, a positive box. Names the file and the
// first bad value.
InitialState checked(InitialState s, const std::filesystem::path& file) {
  const auto bad = [&](const std::string& what) {
    throw IoError(fmt::format("system.initial = '{}': {}", file.string(), what));
  };
  const std::size_t n = s.radius.size(), d = std::size_t(s.dimension);
  if (n == 0) bad("holds no particles");
  if (s.species.size() != n)
    bad(fmt::format("{} radii but {} species: every particle needs one of each", n, s.species.size()));
  if (s.position.size() != n * d || s.velocity.size() != n * d)
    bad(fmt::format("{} particles but {} position and {} velocity values (expected {} each)", n, s.position.size(),
                    s.velocity.size(), n * d));
  if (!(std::isfinite(s.box_length) && s.box_length > 0))
    bad(fmt::format("box length {} is not positive", s.box_length));
  if (!std::isfinite(s.lees_edwards_offset))
    bad(fmt::format("Lees-Edwards offset {} is not finite", s.lees_edwards_offset));
  if (!std::isfinite(s.strain)) bad(fmt::format("strain {} is not finite", s.strain));
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(s.radius[i]) && s.radius[i] > 0 && s.radius[i] < s.box_length))
      bad(fmt::format("particle {} has radius {}; radii must be positive and below the box length {}", i, s.radius[i],
                      s.box_length));
    if (s.species[i] != 0 && s.species[i] != 1)
      bad(fmt::format("particle {} has species {}; it must be 0 or 1", i, s.species[i]));
    for (std::size_t a = 0; a < d; ++a) {
      if (!std::isfinite(s.position[i * d + a])) bad(fmt::format("particle {} has a non-finite position", i));
      if (!std::isfinite(s.velocity[i * d + a])) bad(fmt::format("particle {} has a non-finite velocity", i));
    }
  }
  return s;
}

InitialState read_any(const std::filesystem::path& file, int dimension, int text_dimension) {
  if (is_hdf5(file))
    return is_checkpoint_file(file) ? from_checkpoint(file, dimension) : from_run_file(file, dimension);
  if (looks_like_xyz(file)) return read_xyz(file, text_dimension);
  return read_lammps_data(file, text_dimension);
}

}  // namespace

InitialState read_initial_state(const std::filesystem::path& file, int dimension, int text_dimension) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw IoError("system.initial = '" + file.string() + "': no such file");
  if (std::filesystem::is_directory(file, ec))
    throw IoError("system.initial = '" + file.string() + "': is a directory, not a state file");
  std::ifstream probe(file);
  if (!probe) throw IoError("system.initial = '" + file.string() + "': cannot be read");
  return checked(read_any(file, dimension, text_dimension ? text_dimension : dimension), file);
}

}  // namespace granflow::io
