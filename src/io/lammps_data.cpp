#include "io/lammps_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/xyz.hpp"  // text_io helpers

namespace granflow::io {
namespace {

namespace fs = std::filesystem;
using text_io::fail;

// One line of the file, split at the first '#'.
struct Line {
  std::size_t number = 0;    // 1-based
  std::string_view text;     // before '#', trimmed
  std::string_view comment;  // after '#', trimmed
};

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// The file's lines one at a time, each split at its first '#', as
// std::getline gives them (a last line without '\n' counts). Nothing but the
// current line is held: a state of many atoms is parsed as it is read, and
// its text never sits in memory whole (peak RSS).
class LineStream {
 public:
  explicit LineStream(const fs::path& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) fail(file, 0, "cannot open file for reading");
  }

  // The next line into `line` (its views live until the next call), or false at the end.
  bool next(Line& line) {
    if (!std::getline(in_, buffer_)) {
      if (in_.bad()) fail(file_, 0, "read error");
      return false;
    }
    if (!buffer_.empty() && buffer_.back() == '\r') buffer_.pop_back();  // files from Windows
    const std::string_view full = buffer_;
    const auto hash = full.find('#');
    line = Line{++number_, trim(full.substr(0, hash)), {}};
    if (hash != std::string_view::npos) line.comment = trim(full.substr(hash + 1));
    return true;
  }

 private:
  const fs::path& file_;
  std::ifstream in_;
  std::string buffer_;
  std::size_t number_ = 0;
};

// ---------------------------------------------------------------- header

struct HeaderKeyword {
  std::string_view name;
  std::size_t values;
  bool integer;
};

// Header keywords LAMMPS writes; counts we do not use still size sections.
constexpr HeaderKeyword kHeaderKeywords[] = {
    {"atoms", 1, true},
    {"atom types", 1, true},
    {"bonds", 1, true},
    {"bond types", 1, true},
    {"angles", 1, true},
    {"angle types", 1, true},
    {"dihedrals", 1, true},
    {"dihedral types", 1, true},
    {"impropers", 1, true},
    {"improper types", 1, true},
    {"ellipsoids", 1, true},
    {"lines", 1, true},
    {"triangles", 1, true},
    {"bodies", 1, true},
    {"extra bond per atom", 1, true},
    {"extra angle per atom", 1, true},
    {"extra dihedral per atom", 1, true},
    {"extra improper per atom", 1, true},
    {"extra special per atom", 1, true},
    {"xlo xhi", 2, false},
    {"ylo yhi", 2, false},
    {"zlo zhi", 2, false},
    {"xy xz yz", 3, false},
};

struct HeaderEntry {
  std::vector<double> values;
  std::size_t line = 0;
};

using Header = std::map<std::string, HeaderEntry, std::less<>>;

// The keyword whose words end the token list, e.g. "atom types" in "2 atom types".
const HeaderKeyword* match_keyword(const std::vector<std::string_view>& tokens) {
  for (const HeaderKeyword& keyword : kHeaderKeywords) {
    const auto words = text_io::split_whitespace(keyword.name);
    if (words.size() > tokens.size()) continue;
    if (std::equal(words.begin(), words.end(), tokens.end() - words.size())) return &keyword;
  }
  return nullptr;
}

void parse_header_line(const fs::path& file, const Line& line, Header& header) {
  const auto tokens = text_io::split_whitespace(line.text);
  const HeaderKeyword* keyword = match_keyword(tokens);
  if (!keyword)
    fail(file, line.number,
         fmt::format("unknown header line '{}', expected e.g. 'N atoms', "
                     "'M atom types', 'xlo xhi', 'xy xz yz'",
                     line.text));
  const std::size_t words = text_io::split_whitespace(keyword->name).size();
  const std::size_t nvalues = tokens.size() - words;
  if (nvalues != keyword->values)
    fail(file, line.number,
         fmt::format("header line '{}' has {} values, '{}' needs {}", line.text, nvalues, keyword->name,
                     keyword->values));
  const std::string name(keyword->name);
  if (const auto seen = header.find(name); seen != header.end())
    fail(file, line.number, fmt::format("header '{}' given twice (first on line {})", name, seen->second.line));
  HeaderEntry entry{{}, line.number};
  for (std::size_t k = 0; k < nvalues; ++k) {
    const auto integer = text_io::parse_integer(tokens[k]);
    const auto real = text_io::parse_real(tokens[k]);
    if (keyword->integer ? !integer || *integer < 0 : !real)
      fail(file, line.number,
           fmt::format("'{}' value '{}' is not a {}", name, tokens[k],
                       keyword->integer ? "non-negative integer" : "finite number"));
    // Counts beyond 32 bits are typos or damage; they would overflow the section lengths.
    constexpr long long kMaxCount = 2147483647;
    if (keyword->integer && *integer > kMaxCount)
      fail(file, line.number,
           fmt::format("'{}' value {} is larger than granflow reads (at most {})", name, tokens[k], kMaxCount));
    entry.values.push_back(keyword->integer ? static_cast<double>(*integer) : *real);
  }
  header.emplace(name, std::move(entry));
}

std::optional<long long> header_count(const Header& header, std::string_view name) {
  const auto found = header.find(name);
  if (found == header.end()) return std::nullopt;
  return static_cast<long long>(found->second.values[0]);
}

// ---------------------------------------------------------------- sections

struct SectionKind {
  std::string_view name;
  std::string_view count_keyword;  // header keyword giving the number of lines
};

constexpr SectionKind kSections[] = {
    {"Atoms", "atoms"},
    {"Velocities", "atoms"},
    {"Masses", "atom types"},
    {"Pair Coeffs", "atom types"},
    {"PairIJ Coeffs", "atom types"},  // one line per type pair, see section_length
    {"Bond Coeffs", "bond types"},
    {"Angle Coeffs", "angle types"},
    {"Dihedral Coeffs", "dihedral types"},
    {"Improper Coeffs", "improper types"},
    {"BondBond Coeffs", "angle types"},
    {"BondAngle Coeffs", "angle types"},
    {"MiddleBondTorsion Coeffs", "dihedral types"},
    {"EndBondTorsion Coeffs", "dihedral types"},
    {"AngleTorsion Coeffs", "dihedral types"},
    {"AngleAngleTorsion Coeffs", "dihedral types"},
    {"BondBond13 Coeffs", "dihedral types"},
    {"AngleAngle Coeffs", "improper types"},
    {"Bonds", "bonds"},
    {"Angles", "angles"},
    {"Dihedrals", "dihedrals"},
    {"Impropers", "impropers"},
    {"Ellipsoids", "ellipsoids"},
    {"Lines", "lines"},
    {"Triangles", "triangles"},
};

const SectionKind* section_kind(std::string_view text) {
  for (const SectionKind& kind : kSections)
    if (kind.name == text) return &kind;
  return nullptr;
}

long long section_length(const fs::path& file, const Line& line, const SectionKind& kind, const Header& header) {
  const auto count = header_count(header, kind.count_keyword);
  if (!count)
    fail(file, line.number, fmt::format("{} section but the header has no '{}' line", kind.name, kind.count_keyword));
  if (kind.name == "PairIJ Coeffs") return *count * (*count + 1) / 2;
  return *count;
}

// ---------------------------------------------------------------- box

struct Box {
  std::array<double, 3> origin{};
  double length = 0;
  double offset = 0;  // xy tilt
};

std::array<double, 2> bounds(const fs::path& file, const Header& header, std::string_view name) {
  const auto found = header.find(name);
  if (found == header.end()) fail(file, 0, fmt::format("header has no '{}' line", name));
  const auto& v = found->second.values;
  if (!(v[1] > v[0]))
    fail(file, found->second.line, fmt::format("'{}' bounds {} {} are empty, expected lo < hi", name, v[0], v[1]));
  return {v[0], v[1]};
}

Box parse_box(const fs::path& file, const Header& header, int dimension) {
  const auto x = bounds(file, header, "xlo xhi");
  const auto y = bounds(file, header, "ylo yhi");
  Box box;
  box.length = x[1] - x[0];
  box.origin = {x[0], y[0], 0.0};
  const double tol = 1e-9 * box.length;
  const auto same_length = [&](const std::array<double, 2>& b) { return std::abs((b[1] - b[0]) - box.length) <= tol; };
  if (dimension == 2 && !same_length(y))
    fail(file, 0,
         fmt::format("box is not a square: x and y lengths are {} and {}, they must "
                     "agree within 1e-9 relative",
                     box.length, y[1] - y[0]));
  if (dimension == 3) {
    const auto z = bounds(file, header, "zlo zhi");
    box.origin[2] = z[0];
    if (!same_length(y) || !same_length(z))
      fail(file, 0,
           fmt::format("box is not a cube: x, y, z lengths are {}, {}, {}, they must "
                       "agree within 1e-9 relative",
                       box.length, y[1] - y[0], z[1] - z[0]));
  }
  if (const auto tilt = header.find("xy xz yz"); tilt != header.end()) {
    const auto& t = tilt->second.values;
    if (std::abs(t[1]) > tol || std::abs(t[2]) > tol)
      fail(file, tilt->second.line,
           fmt::format("tilt xz = {}, yz = {}, Lees-Edwards shear "
                       "needs xz = yz = 0",
                       t[1], t[2]));
    box.offset = t[0];
  }
  return box;
}

// ---------------------------------------------------------------- atoms

struct Atom {
  long long id = 0;
  double diameter = 0;
  std::array<double, 3> x{};
  std::size_t line = 0;
};

struct Velocity {
  long long id = 0;
  std::array<double, 3> v{};
  std::size_t line = 0;
};

double real_at(const fs::path& file, const Line& line, std::string_view what, std::string_view token) {
  const auto value = text_io::parse_real(token);
  if (!value) fail(file, line.number, fmt::format("{} '{}' is not a finite number", what, token));
  return *value;
}

long long integer_at(const fs::path& file, const Line& line, std::string_view what, std::string_view token,
                     long long lo, long long hi) {
  const auto value = text_io::parse_integer(token);
  if (!value || *value < lo || *value > hi)
    fail(file, line.number, fmt::format("{} '{}' is not an integer in [{}, {}]", what, token, lo, hi));
  return *value;
}

Atom parse_atom(const fs::path& file, const Line& line, long long types) {
  const auto t = text_io::split_whitespace(line.text);
  if (t.size() != 7 && t.size() != 10)
    fail(file, line.number,
         fmt::format("Atoms line has {} columns, atom_style sphere needs 7 or "
                     "10 (id type diameter density x y z [ix iy iz])",
                     t.size()));
  constexpr long long kMax = std::numeric_limits<long long>::max();
  Atom atom;
  atom.line = line.number;
  atom.id = integer_at(file, line, "atom id", t[0], 1, kMax);
  integer_at(file, line, "atom type", t[1], 1, types);  // species come from the radii
  atom.diameter = real_at(file, line, "diameter", t[2]);
  if (!(atom.diameter > 0)) fail(file, line.number, fmt::format("diameter {} must be positive", atom.diameter));
  real_at(file, line, "density", t[3]);
  for (int a = 0; a < 3; ++a) atom.x[a] = real_at(file, line, "coordinate", t[4 + a]);
  // Image flags are checked for syntax only: the engine wraps positions itself.
  for (std::size_t k = 7; k < t.size(); ++k) integer_at(file, line, "image flag", t[k], -kMax, kMax);
  return atom;
}

Velocity parse_velocity(const fs::path& file, const Line& line, int dimension) {
  const auto t = text_io::split_whitespace(line.text);
  if (t.size() != 4 && t.size() != 7)
    fail(file, line.number,
         fmt::format("Velocities line has {} columns, atom_style sphere needs "
                     "4 or 7 (id vx vy vz [wx wy wz])",
                     t.size()));
  Velocity vel;
  vel.line = line.number;
  vel.id = integer_at(file, line, "atom id", t[0], 1, std::numeric_limits<long long>::max());
  for (int a = 0; a < 3; ++a) vel.v[a] = real_at(file, line, "velocity", t[1 + a]);
  // Angular velocities are ignored: granflow's contacts are frictionless.
  for (std::size_t k = 4; k < t.size(); ++k) real_at(file, line, "angular velocity", t[k]);
  if (dimension == 2 && vel.v[2] != 0)
    fail(file, line.number, fmt::format("vz = {}, a 2D state needs vz = 0", vel.v[2]));
  return vel;
}

template <class Record>
void sort_by_id(const fs::path& file, std::string_view section, std::vector<Record>& records) {
  std::sort(records.begin(), records.end(), [](const Record& a, const Record& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < records.size(); ++k)
    if (records[k].id == records[k - 1].id)
      fail(file, std::max(records[k].line, records[k - 1].line),
           fmt::format("atom id {} appears twice in {} (lines {} and {})", records[k].id, section,
                       std::min(records[k].line, records[k - 1].line), std::max(records[k].line, records[k - 1].line)));
}

// Each atom of Atoms has exactly one line in Velocities (both sorted by id):
// the first mismatch names an id missing on one side.
void check_velocity_ids(const fs::path& file, const std::vector<Atom>& atoms, const std::vector<Velocity>& velocities) {
  for (std::size_t k = 0; k < atoms.size(); ++k) {
    if (velocities[k].id < atoms[k].id)
      fail(file, velocities[k].line, fmt::format("Velocities has atom id {}, which is not in Atoms", velocities[k].id));
    if (velocities[k].id > atoms[k].id)
      fail(file, atoms[k].line, fmt::format("atom id {} has no line in Velocities", atoms[k].id));
  }
}

// A 2D state lives in one z plane; dropping z must not lose information.
void check_flat(const fs::path& file, const std::vector<Atom>& atoms) {
  for (const Atom& atom : atoms)
    if (atom.x[2] != atoms.front().x[2])
      fail(file, atom.line,
           fmt::format("z = {} differs from z = {} on line {}, a 2D state needs "
                       "all z equal",
                       atom.x[2], atoms.front().x[2], atoms.front().line));
}

InitialState build_state(const fs::path& file, const Box& box, const std::vector<Atom>& atoms,
                         const std::vector<Velocity>& velocities, int d) {
  InitialState state;
  state.dimension = d;
  state.box_length = box.length;
  state.lees_edwards_offset = box.offset;
  state.strain = box.offset / box.length;
  state.position.assign(atoms.size() * d, 0.0);
  state.velocity.assign(atoms.size() * d, 0.0);
  for (std::size_t k = 0; k < atoms.size(); ++k) {
    state.radius.push_back(atoms[k].diameter / 2);
    for (int a = 0; a < d; ++a) state.position[k * d + a] = atoms[k].x[a] - box.origin[a];
    // Under fix deform remap x, LAMMPS stores the nonaffine (peculiar) velocity, which
    // is what granflow keeps, so the values are taken as-is.
    if (!velocities.empty())
      for (int a = 0; a < d; ++a) state.velocity[k * d + a] = velocities[k].v[a];
  }
  state.species = text_io::species_from_radius(state.radius, file);
  return state;
}

// The sections after the header, from `line` (the first section keyword)
// on: Atoms and Velocities parsed line by line, the others counted and
// skipped. Each section's length is the header's count.
struct ParsedSections {
  std::vector<Atom> atoms;
  std::vector<Velocity> velocities;
  bool has_atoms = false;
};

ParsedSections parse_sections(const fs::path& file, LineStream& lines, Line line, bool have_line, const Header& header,
                              int dimension, std::uintmax_t file_bytes) {
  ParsedSections out;
  const long long types = header_count(header, "atom types").value_or(0);
  // Room for the declared atoms, but no more than the file could hold (a
  // line is at least 8 bytes), so a wrong count cannot allocate wildly.
  const auto expected = std::size_t(
      std::min<std::uintmax_t>(std::uintmax_t(header_count(header, "atoms").value_or(0)), file_bytes / 8 + 1));
  std::map<std::string, std::size_t, std::less<>> seen;  // section -> its line
  std::string previous;
  while (have_line) {
    if (line.text.empty()) {
      have_line = lines.next(line);
      continue;
    }
    const SectionKind* kind = section_kind(line.text);
    if (!kind)
      fail(
          file, line.number,
          fmt::format(
              "'{}' is not a section keyword (Atoms, Velocities, Masses, ...){}", line.text,
              previous.empty() ? "" : ", or the " + previous + " section above has more lines than the header counts"));
    const std::string name(kind->name);
    if (const auto first = seen.find(name); first != seen.end())
      fail(file, line.number, fmt::format("second {} section (first on line {})", name, first->second));
    seen.emplace(name, line.number);
    const std::size_t section_line = line.number;
    const bool atoms = name == "Atoms", velocities = name == "Velocities";
    if (atoms && !line.comment.empty() && text_io::split_whitespace(line.comment)[0] != "sphere")
      fail(file, line.number, fmt::format("Atoms section is marked '# {}', expected atom_style sphere", line.comment));
    if (atoms) out.atoms.reserve(expected);
    if (velocities) out.velocities.reserve(expected);
    const long long length = section_length(file, line, *kind, header);
    long long body = 0;
    have_line = false;  // the body's non-blank lines, until a section keyword or the count
    while (body < length && lines.next(line)) {
      if (line.text.empty()) continue;
      if (section_kind(line.text)) {
        have_line = true;
        break;
      }
      if (atoms) out.atoms.push_back(parse_atom(file, line, types));
      if (velocities) out.velocities.push_back(parse_velocity(file, line, dimension));
      ++body;
    }
    if (body < length)
      fail(file, section_line,
           fmt::format("{} section has {} lines, the header's '{}' count needs {}", kind->name, body,
                       kind->count_keyword, length));
    if (!have_line) have_line = lines.next(line);
    out.has_atoms = out.has_atoms || atoms;
    previous = name;
  }
  return out;
}

}  // namespace

InitialState read_lammps_data(const std::filesystem::path& file, int dimension) {
  text_io::check_dimension(file, dimension);
  LineStream lines(file);
  Line line;
  lines.next(line);  // line 1, the title
  // Header lines up to the first section keyword.
  Header header;
  bool have_line = false;
  while ((have_line = lines.next(line)) && !section_kind(line.text))
    if (!line.text.empty()) parse_header_line(file, line, header);
  const auto atom_count = header_count(header, "atoms");
  if (!atom_count) fail(file, 0, "header has no 'N atoms' line");
  if (*atom_count < 2)
    fail(file, header.at("atoms").line, fmt::format("header declares {} atoms, need at least 2", *atom_count));
  if (!header_count(header, "atom types")) fail(file, 0, "header has no 'M atom types' line");
  const Box box = parse_box(file, header, dimension);
  std::error_code unknown_size;
  const std::uintmax_t bytes = std::filesystem::file_size(file, unknown_size);
  ParsedSections parsed =
      parse_sections(file, lines, line, have_line, header, dimension, unknown_size ? std::uintmax_t(1) << 20 : bytes);
  if (!parsed.has_atoms) fail(file, 0, "no Atoms section, expected 'Atoms # sphere'");
  sort_by_id(file, "Atoms", parsed.atoms);
  if (dimension == 2) check_flat(file, parsed.atoms);
  if (!parsed.velocities.empty()) {
    sort_by_id(file, "Velocities", parsed.velocities);
    check_velocity_ids(file, parsed.atoms, parsed.velocities);
  }
  return build_state(file, box, parsed.atoms, parsed.velocities, dimension);
}

}  // namespace granflow::io
