#include "io/lammps_dump.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <optional>
#include <string_view>

#include "io/xyz.hpp"  // text_io helpers

namespace granflow::io {
namespace {

namespace fs = std::filesystem;

std::string_view trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// Where each quantity is among a frame's ATOMS columns (-1 = absent).
struct Columns {
  int count = 0;
  int id = -1, type = -1, radius = -1;
  bool diameter = false;
  std::array<int, 3> position{-1, -1, -1}, velocity{-1, -1, -1};
  std::string position_kind;  // "x", "xs" or "xu"
};

}  // namespace

LammpsDumpReader::LammpsDumpReader(const fs::path& file, int dimension)
    : file_(file), dimension_(dimension), in_(file, std::ios::binary) {
  text_io::check_dimension(file, dimension);
  std::error_code ec;
  if (fs::is_directory(file, ec)) text_io::fail(file, 0, "is a directory, expected a LAMMPS text dump");
  if (!in_) text_io::fail(file, 0, "cannot open file for reading");
}

void LammpsDumpReader::fail(std::size_t line, const std::string& what) const { text_io::fail(file_, line, what); }

bool LammpsDumpReader::line(std::string& out) {
  if (!std::getline(in_, out)) {
    if (in_.bad()) fail(0, "read error");
    return false;
  }
  if (!out.empty() && out.back() == '\r') out.pop_back();
  ++number_;
  return true;
}

bool LammpsDumpReader::next(DumpFrame& f) {
  std::string text;
  // Blank lines between frames are allowed; the end of the file ends the dump.
  do {
    if (!line(text)) return false;
  } while (trimmed(text).empty());
  const auto expect_item = [&](std::string_view item, const char* after) {
    if (!line(text)) fail(number_, fmt::format("the file ends after {}; expected '{}'", after, item));
    if (!starts_with(trimmed(text), item))
      fail(number_,
           fmt::format("expected '{}' ({}), found '{}'", item, after, std::string(trimmed(text)).substr(0, 60)));
  };
  const auto number_line = [&](const char* what) {
    if (!line(text)) fail(number_, fmt::format("the file ends before the {}", what));
    const auto tokens = text_io::split_whitespace(text);
    const auto value = tokens.size() == 1 ? text_io::parse_integer(tokens[0]) : std::nullopt;
    if (!value) fail(number_, fmt::format("expected the {} (an integer), found '{}'", what, text.substr(0, 60)));
    return static_cast<std::int64_t>(*value);
  };
  if (!starts_with(trimmed(text), "ITEM: TIMESTEP"))
    fail(number_, fmt::format("expected 'ITEM: TIMESTEP' (the start of frame {}), found '{}'", frames_ + 1,
                              std::string(trimmed(text)).substr(0, 60)));
  f = DumpFrame{};
  f.line = number_;
  f.step = number_line("timestep");
  // Optional items before the atom count (dump_modify units yes / time yes).
  if (!line(text)) fail(number_, "the file ends after the timestep; expected 'ITEM: NUMBER OF ATOMS'");
  while (starts_with(trimmed(text), "ITEM: UNITS") || starts_with(trimmed(text), "ITEM: TIME")) {
    const bool units = starts_with(trimmed(text), "ITEM: UNITS");
    if (!line(text)) fail(number_, "the file ends inside the frame header");
    if (units) units_ = std::string(trimmed(text));
    if (!line(text)) fail(number_, "the file ends inside the frame header; expected 'ITEM: NUMBER OF ATOMS'");
  }
  if (!starts_with(trimmed(text), "ITEM: NUMBER OF ATOMS"))
    fail(number_,
         fmt::format("expected 'ITEM: NUMBER OF ATOMS', found '{}'", std::string(trimmed(text)).substr(0, 60)));
  const std::int64_t n = number_line("number of atoms");
  if (n < 2) fail(number_, fmt::format("the frame has {} atoms, need at least 2", n));
  if (frames_ > 0 && static_cast<std::size_t>(n) != first_ids_.size())
    fail(number_, fmt::format("frame {} (step {}) has {} atoms, the first frame {}: the atom count must not change",
                              frames_ + 1, f.step, n, first_ids_.size()));

  // ---- box
  expect_item("ITEM: BOX BOUNDS", "the atom count");
  const std::size_t box_line = number_;
  auto box_tokens = text_io::split_whitespace(text);  // ITEM: BOX BOUNDS [xy xz yz] b b b
  std::vector<std::string> boundary;
  for (std::size_t i = 3; i < box_tokens.size(); ++i) {
    const std::string_view t = box_tokens[i];
    if (t == "xy" || t == "xz" || t == "yz")
      f.triclinic = true;
    else if (t == "abc" || t == "origin")
      fail(box_line,
           "a general triclinic box (abc origin) is not supported; granflow needs a box sheared along x (xy tilt)");
    else
      boundary.emplace_back(t);
  }
  if (boundary.size() != 3)
    fail(box_line, fmt::format("expected three boundary flags after 'ITEM: BOX BOUNDS', found {}", boundary.size()));
  const char* axes = "xyz";
  for (int a = 0; a < dimension_; ++a)
    if (boundary[a] != "pp")
      fail(box_line, fmt::format("the boundary along {} is '{}', not periodic ('pp'): granflow needs a periodic box",
                                 axes[a], boundary[a]));
  double bound[3][3] = {};
  for (int a = 0; a < 3; ++a) {
    if (!line(text)) fail(number_, "the file ends inside the box bounds");
    const auto tokens = text_io::split_whitespace(text);
    const std::size_t want = f.triclinic ? 3 : 2;
    if (tokens.size() != want)
      fail(number_, fmt::format("expected {} numbers ({}lo {}hi{}), found {}", want, axes[a], axes[a],
                                f.triclinic ? " tilt" : "", tokens.size()));
    for (std::size_t k = 0; k < want; ++k) {
      const auto v = text_io::parse_real(tokens[k]);
      if (!v) fail(number_, fmt::format("box bound '{}' is not a finite number", tokens[k]));
      bound[a][k] = *v;
    }
  }
  f.xy = bound[0][2];
  f.xz = bound[1][2];
  f.yz = bound[2][2];
  // A triclinic dump gives the bounding box; the cell is inside it (LAMMPS's Howto triclinic).
  const double xlo = bound[0][0] - std::min({0.0, f.xy, f.xz, f.xy + f.xz});
  const double xhi = bound[0][1] - std::max({0.0, f.xy, f.xz, f.xy + f.xz});
  const double ylo = bound[1][0] - std::min(0.0, f.yz);
  const double yhi = bound[1][1] - std::max(0.0, f.yz);
  f.lo[0] = xlo;
  f.lo[1] = ylo;
  f.lo[2] = bound[2][0];
  f.length[0] = xhi - xlo;
  f.length[1] = yhi - ylo;
  f.length[2] = bound[2][1] - bound[2][0];
  for (int a = 0; a < dimension_; ++a)
    if (!(f.length[a] > 0)) fail(box_line + 1 + a, fmt::format("the box has no positive length along {}", axes[a]));
  if (f.xz != 0 || f.yz != 0)
    fail(box_line + 2, fmt::format("tilt xz = {:g}, yz = {:g}: granflow shears along x with the gradient along y, "
                                   "only the xy tilt may be non-zero",
                                   f.xz, f.yz));

  // ---- atoms
  expect_item("ITEM: ATOMS", "the box bounds");
  const std::size_t atoms_line = number_;
  const auto names = text_io::split_whitespace(text);
  Columns c;
  c.count = static_cast<int>(names.size()) - 2;
  for (int k = 0; k < c.count; ++k) {
    const std::string_view name = names[static_cast<std::size_t>(k) + 2];
    const auto axis = [&](std::string_view prefix, std::string_view suffix) {
      for (int a = 0; a < 3; ++a)
        if (name == std::string(prefix) + axes[a] + std::string(suffix)) return a;
      return -1;
    };
    if (name == "id")
      c.id = k;
    else if (name == "type")
      c.type = k;
    else if (name == "radius" || name == "diameter") {
      if (c.radius >= 0) fail(atoms_line, "the dump has both radius and diameter columns");
      c.radius = k;
      c.diameter = name == "diameter";
    } else if (int a = axis("v", ""); a >= 0)
      c.velocity[a] = k;
    else {
      for (const char* kind : {"", "s", "u"}) {
        const int p = axis("", kind);
        if (p < 0) continue;
        const std::string this_kind = std::string("x") + kind;
        if (c.position[p] >= 0 || (!c.position_kind.empty() && c.position_kind != this_kind))
          fail(atoms_line, fmt::format("the positions are given twice (column '{}' beside {} columns); keep one of "
                                       "x y z, xs ys zs or xu yu zu",
                                       name, c.position_kind));
        c.position[p] = k;
        c.position_kind = this_kind;
      }
    }
  }
  std::vector<std::string> missing;
  if (c.id < 0) missing.emplace_back("id");
  const std::string pk = c.position_kind.empty() ? "x" : c.position_kind;
  for (int a = 0; a < dimension_; ++a) {
    if (c.position[a] < 0) missing.push_back(std::string(1, axes[a]) + pk.substr(1));
    if (c.velocity[a] < 0) missing.push_back(std::string("v") + axes[a]);
  }
  if (c.radius < 0) missing.emplace_back("radius or diameter");
  if (!missing.empty())
    fail(atoms_line,
         fmt::format("the ATOMS columns have no {} (a {}D import needs id, {} {}{}, vx vy{} and radius or "
                     "diameter)",
                     fmt::join(missing, ", "), dimension_, pk, std::string("y") + pk.substr(1),
                     dimension_ == 3 ? " " + std::string("z") + pk.substr(1) : "", dimension_ == 3 ? " vz" : ""));
  if (frames_ == 0) {
    position_kind_ = c.position_kind;
    radius_kind_ = c.diameter ? "diameter" : "radius";
  } else if (c.position_kind != position_kind_)
    fail(atoms_line,
         fmt::format("positions are '{}' columns here and '{}' in the first frame", c.position_kind, position_kind_));

  const auto count = static_cast<std::size_t>(n);
  std::vector<std::int64_t> id(count);
  std::vector<int> type(count, 0);
  std::vector<double> pos(count * 3, 0.0), vel(count * 3, 0.0), rad(count);
  std::vector<double> values(static_cast<std::size_t>(c.count));
  for (std::size_t i = 0; i < count; ++i) {
    if (!line(text))
      fail(number_, fmt::format("the file ends after {} of the frame's {} atoms (step {}): the last frame is "
                                "incomplete",
                                i, count, f.step));
    const auto tokens = text_io::split_whitespace(text);
    if (tokens.size() != values.size()) {
      if (!tokens.empty() && starts_with(tokens[0], "ITEM:"))
        fail(number_, fmt::format("'{}' after {} of the frame's {} atoms (step {}): atoms are missing",
                                  text.substr(0, 40), i, count, f.step));
      fail(number_, fmt::format("expected {} columns ({}), found {}", values.size(),
                                fmt::join(names.begin() + 2, names.end(), " "), tokens.size()));
    }
    const auto idv = text_io::parse_integer(tokens[static_cast<std::size_t>(c.id)]);
    if (!idv) fail(number_, fmt::format("atom id '{}' is not an integer", tokens[static_cast<std::size_t>(c.id)]));
    id[i] = *idv;
    if (c.type >= 0) {
      const auto t = text_io::parse_integer(tokens[static_cast<std::size_t>(c.type)]);
      if (!t) fail(number_, fmt::format("atom type '{}' is not an integer", tokens[static_cast<std::size_t>(c.type)]));
      type[i] = static_cast<int>(*t);
    }
    const auto real = [&](int k, const char* what) {
      const auto v = text_io::parse_real(tokens[static_cast<std::size_t>(k)]);
      if (!v) fail(number_, fmt::format("{} '{}' is not a finite number", what, tokens[static_cast<std::size_t>(k)]));
      return *v;
    };
    double s[3] = {0, 0, 0};
    for (int a = 0; a < dimension_; ++a) {
      s[a] = real(c.position[a], "position");
      vel[i * 3 + a] = real(c.velocity[a], "velocity");
    }
    if (dimension_ == 2 && c.position[2] >= 0) s[2] = real(c.position[2], "position");
    if (c.position_kind == "xs") {  // fractional in the cell: r = lo + s_x a + s_y b + s_z c
      pos[i * 3 + 0] = f.lo[0] + s[0] * f.length[0] + s[1] * f.xy + s[2] * f.xz;
      pos[i * 3 + 1] = f.lo[1] + s[1] * f.length[1] + s[2] * f.yz;
      pos[i * 3 + 2] = f.lo[2] + s[2] * f.length[2];
    } else {
      for (int a = 0; a < 3; ++a) pos[i * 3 + a] = s[a];
    }
    rad[i] = real(c.radius, c.diameter ? "diameter" : "radius");
    if (c.diameter) rad[i] /= 2;
    if (!(rad[i] > 0))
      fail(number_,
           fmt::format("{} {} is not positive", c.diameter ? "diameter" : "radius", rad[i] * (c.diameter ? 2 : 1)));
  }
  // Atoms in ascending id.
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  f.id.resize(count);
  f.type.resize(count);
  f.position.resize(count * 3);
  f.velocity.resize(count * 3);
  f.radius.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = order[k];
    f.id[k] = id[i];
    f.type[k] = type[i];
    f.radius[k] = rad[i];
    for (int a = 0; a < 3; ++a) {
      f.position[k * 3 + a] = pos[i * 3 + a];
      f.velocity[k * 3 + a] = vel[i * 3 + a];
    }
    if (k > 0 && f.id[k] == f.id[k - 1])
      fail(atoms_line, fmt::format("atom id {} appears twice in the frame at step {}", f.id[k], f.step));
  }
  if (frames_ == 0)
    first_ids_ = f.id;
  else if (f.id != first_ids_) {
    std::size_t k = 0;
    while (f.id[k] == first_ids_[k]) ++k;
    fail(atoms_line, fmt::format("the frame at step {} has atom id {} where the first frame has {}: the atoms must "
                                 "not change",
                                 f.step, f.id[k], first_ids_[k]));
  }
  ++frames_;
  return true;
}

bool looks_like_lammps_dump(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  return in && std::getline(in, first) && starts_with(trimmed(first), "ITEM: TIMESTEP");
}

}  // namespace granflow::io
