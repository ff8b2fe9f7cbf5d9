#include "io/lammps_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/xyz.hpp"  // text_io helpers

namespace granflow {
namespace {

namespace fs = std::filesystem;
using text_io::fail;

// One line of the file, split at the first '#'.
struct Line {
  std::size_t number = 0;   // 1-based
  std::string_view text;    // before '#', trimmed
  std::string_view comment; // after '#', trimmed
};

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<Line> split_comments(const std::vector<std::string_view>& raw) {
  std::vector<Line> lines;
  lines.reserve(raw.size());
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const std::string_view full = raw[k];
    const auto hash = full.find('#');
    Line line{k + 1, trim(full.substr(0, hash)), {}};
    if (hash != std::string_view::npos) line.comment = trim(full.substr(hash + 1));
    lines.push_back(line);
  }
  return lines;
}

// ---------------------------------------------------------------- header

struct HeaderKeyword {
  std::string_view name;
  std::size_t values;
  bool integer;
};

// Header keywords LAMMPS writes; counts we do not use still size sections.
constexpr HeaderKeyword kHeaderKeywords[] = {
    {"atoms", 1, true},          {"atom types", 1, true},
    {"bonds", 1, true},          {"bond types", 1, true},
    {"angles", 1, true},         {"angle types", 1, true},
    {"dihedrals", 1, true},      {"dihedral types", 1, true},
    {"impropers", 1, true},      {"improper types", 1, true},
    {"ellipsoids", 1, true},     {"lines", 1, true},
    {"triangles", 1, true},      {"bodies", 1, true},
    {"extra bond per atom", 1, true},     {"extra angle per atom", 1, true},
    {"extra dihedral per atom", 1, true}, {"extra improper per atom", 1, true},
    {"extra special per atom", 1, true},
    {"xlo xhi", 2, false},       {"ylo yhi", 2, false},
    {"zlo zhi", 2, false},       {"xy xz yz", 3, false},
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
    fail(file, line.number, fmt::format("unknown header line '{}', expected e.g. 'N atoms', "
                                        "'M atom types', 'xlo xhi', 'xy xz yz'", line.text));
  const std::size_t words = text_io::split_whitespace(keyword->name).size();
  const std::size_t nvalues = tokens.size() - words;
  if (nvalues != keyword->values)
    fail(file, line.number, fmt::format("header line '{}' has {} values, '{}' needs {}",
                                        line.text, nvalues, keyword->name, keyword->values));
  const std::string name(keyword->name);
  if (const auto seen = header.find(name); seen != header.end())
    fail(file, line.number, fmt::format("header '{}' given twice (first on line {})", name,
                                        seen->second.line));
  HeaderEntry entry{{}, line.number};
  for (std::size_t k = 0; k < nvalues; ++k) {
    const auto integer = text_io::parse_integer(tokens[k]);
    const auto real = text_io::parse_real(tokens[k]);
    if (keyword->integer ? !integer || *integer < 0 : !real)
      fail(file, line.number, fmt::format("'{}' value '{}' is not a {}", name, tokens[k],
                                          keyword->integer ? "non-negative integer"
                                                           : "finite number"));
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

struct Section {
  std::size_t line = 0;
  std::string_view comment;  // e.g. "sphere" after "Atoms #"
  std::vector<Line> body;
};

using Sections = std::map<std::string, Section, std::less<>>;

long long section_length(const fs::path& file, const Line& line, const SectionKind& kind,
                         const Header& header) {
  const auto count = header_count(header, kind.count_keyword);
  if (!count)
    fail(file, line.number, fmt::format("{} section but the header has no '{}' line", kind.name,
                                        kind.count_keyword));
  if (kind.name == "PairIJ Coeffs") return *count * (*count + 1) / 2;
  return *count;
}

// Collects the next `length` non-blank lines as the section body.
std::size_t read_section_body(const fs::path& file, const std::vector<Line>& lines,
                              std::size_t i, const SectionKind& kind, long long length,
                              Section& section) {
  for (; i < lines.size() && static_cast<long long>(section.body.size()) < length; ++i) {
    if (lines[i].text.empty()) continue;
    if (section_kind(lines[i].text)) break;
    section.body.push_back(lines[i]);
  }
  if (static_cast<long long>(section.body.size()) < length)
    fail(file, section.line, fmt::format("{} section has {} lines, the header's '{}' count "
                                         "needs {}", kind.name, section.body.size(),
                                         kind.count_keyword, length));
  return i;
}

// Header lines (after the title line 1) up to the first section keyword.
std::size_t parse_header(const fs::path& file, const std::vector<Line>& lines, Header& header) {
  std::size_t i = 1;
  for (; i < lines.size() && !section_kind(lines[i].text); ++i)
    if (!lines[i].text.empty()) parse_header_line(file, lines[i], header);
  return i;
}

Sections parse_sections(const fs::path& file, const std::vector<Line>& lines, std::size_t i,
                        const Header& header) {
  Sections sections;
  std::string previous;
  for (; i < lines.size(); ++i) {
    if (lines[i].text.empty()) continue;
    const SectionKind* kind = section_kind(lines[i].text);
    if (!kind)
      fail(file, lines[i].number,
           fmt::format("'{}' is not a section keyword (Atoms, Velocities, Masses, ...){}",
                       lines[i].text,
                       previous.empty() ? "" : ", or the " + previous +
                                                   " section above has more lines than the "
                                                   "header counts"));
    const std::string name(kind->name);
    if (const auto seen = sections.find(name); seen != sections.end())
      fail(file, lines[i].number,
           fmt::format("second {} section (first on line {})", name, seen->second.line));
    Section section{lines[i].number, lines[i].comment, {}};
    const long long length = section_length(file, lines[i], *kind, header);
    i = read_section_body(file, lines, i + 1, *kind, length, section) - 1;
    sections.emplace(name, std::move(section));
    previous = name;
  }
  return sections;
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
    fail(file, found->second.line, fmt::format("'{}' bounds {} {} are empty, expected lo < hi",
                                               name, v[0], v[1]));
  return {v[0], v[1]};
}

Box parse_box(const fs::path& file, const Header& header, int dimension) {
  const auto x = bounds(file, header, "xlo xhi");
  const auto y = bounds(file, header, "ylo yhi");
  Box box;
  box.length = x[1] - x[0];
  box.origin = {x[0], y[0], 0.0};
  const double tol = 1e-9 * box.length;
  const auto same_length = [&](const std::array<double, 2>& b) {
    return std::abs((b[1] - b[0]) - box.length) <= tol;
  };
  if (dimension == 2 && !same_length(y))
    fail(file, 0, fmt::format("box is not a square: x and y lengths are {} and {}, they must "
                              "agree within 1e-9 relative", box.length, y[1] - y[0]));
  if (dimension == 3) {
    const auto z = bounds(file, header, "zlo zhi");
    box.origin[2] = z[0];
    if (!same_length(y) || !same_length(z))
      fail(file, 0, fmt::format("box is not a cube: x, y, z lengths are {}, {}, {}, they must "
                                "agree within 1e-9 relative", box.length, y[1] - y[0], z[1] - z[0]));
  }
  if (const auto tilt = header.find("xy xz yz"); tilt != header.end()) {
    const auto& t = tilt->second.values;
    if (std::abs(t[1]) > tol || std::abs(t[2]) > tol)
      fail(file, tilt->second.line, fmt::format("tilt xz = {}, yz = {}, Lees-Edwards shear "
                                                "needs xz = yz = 0", t[1], t[2]));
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

double real_at(const fs::path& file, const Line& line, std::string_view what,
               std::string_view token) {
  const auto value = text_io::parse_real(token);
  if (!value) fail(file, line.number, fmt::format("{} '{}' is not a finite number", what, token));
  return *value;
}

long long integer_at(const fs::path& file, const Line& line, std::string_view what,
                     std::string_view token, long long lo, long long hi) {
  const auto value = text_io::parse_integer(token);
  if (!value || *value < lo || *value > hi)
    fail(file, line.number, fmt::format("{} '{}' is not an integer in [{}, {}]", what, token, lo, hi));
  return *value;
}

Atom parse_atom(const fs::path& file, const Line& line, long long types) {
  const auto t = text_io::split_whitespace(line.text);
  if (t.size() != 7 && t.size() != 10)
    fail(file, line.number, fmt::format("Atoms line has {} columns, atom_style sphere needs 7 or "
                                        "10 (id type diameter density x y z [ix iy iz])",
                                        t.size()));
  constexpr long long kMax = std::numeric_limits<long long>::max();
  Atom atom;
  atom.line = line.number;
  atom.id = integer_at(file, line, "atom id", t[0], 1, kMax);
  integer_at(file, line, "atom type", t[1], 1, types);  // species come from the radii
  atom.diameter = real_at(file, line, "diameter", t[2]);
  if (!(atom.diameter > 0))
    fail(file, line.number, fmt::format("diameter {} must be positive", atom.diameter));
  real_at(file, line, "density", t[3]);
  for (int a = 0; a < 3; ++a) atom.x[a] = real_at(file, line, "coordinate", t[4 + a]);
  // Image flags are checked for syntax only: the engine wraps positions itself.
  for (std::size_t k = 7; k < t.size(); ++k) integer_at(file, line, "image flag", t[k], -kMax, kMax);
  return atom;
}

Velocity parse_velocity(const fs::path& file, const Line& line, int dimension) {
  const auto t = text_io::split_whitespace(line.text);
  if (t.size() != 4 && t.size() != 7)
    fail(file, line.number, fmt::format("Velocities line has {} columns, atom_style sphere needs "
                                        "4 or 7 (id vx vy vz [wx wy wz])", t.size()));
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
  std::sort(records.begin(), records.end(),
            [](const Record& a, const Record& b) { return a.id < b.id; });
  for (std::size_t k = 1; k < records.size(); ++k)
    if (records[k].id == records[k - 1].id)
      fail(file, std::max(records[k].line, records[k - 1].line),
           fmt::format("atom id {} appears twice in {} (lines {} and {})", records[k].id, section,
                       std::min(records[k].line, records[k - 1].line),
                       std::max(records[k].line, records[k - 1].line)));
}

std::vector<Atom> parse_atoms(const fs::path& file, const Sections& sections,
                              const Header& header) {
  const auto found = sections.find("Atoms");
  if (found == sections.end()) fail(file, 0, "no Atoms section, expected 'Atoms # sphere'");
  const Section& section = found->second;
  if (!section.comment.empty() && text_io::split_whitespace(section.comment)[0] != "sphere")
    fail(file, section.line, fmt::format("Atoms section is marked '# {}', expected atom_style "
                                         "sphere", section.comment));
  const long long types = header_count(header, "atom types").value_or(0);
  std::vector<Atom> atoms;
  for (const Line& line : section.body) atoms.push_back(parse_atom(file, line, types));
  sort_by_id(file, "Atoms", atoms);
  return atoms;
}

// Velocities sorted like the atoms; empty when the file has no Velocities section.
std::vector<Velocity> parse_velocities(const fs::path& file, const Sections& sections,
                                       const std::vector<Atom>& atoms, int dimension) {
  const auto found = sections.find("Velocities");
  if (found == sections.end()) return {};
  std::vector<Velocity> velocities;
  for (const Line& line : found->second.body)
    velocities.push_back(parse_velocity(file, line, dimension));
  sort_by_id(file, "Velocities", velocities);
  // Equal counts and unique ids: the first mismatch names an id missing on one side.
  for (std::size_t k = 0; k < atoms.size(); ++k) {
    if (velocities[k].id < atoms[k].id)
      fail(file, velocities[k].line,
           fmt::format("Velocities has atom id {}, which is not in Atoms", velocities[k].id));
    if (velocities[k].id > atoms[k].id)
      fail(file, atoms[k].line, fmt::format("atom id {} has no line in Velocities", atoms[k].id));
  }
  return velocities;
}

// A 2D state lives in one z plane; dropping z must not lose information.
void check_flat(const fs::path& file, const std::vector<Atom>& atoms) {
  for (const Atom& atom : atoms)
    if (atom.x[2] != atoms.front().x[2])
      fail(file, atom.line, fmt::format("z = {} differs from z = {} on line {}, a 2D state needs "
                                        "all z equal", atom.x[2], atoms.front().x[2],
                                        atoms.front().line));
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

}  // namespace

InitialState read_lammps_data(const std::filesystem::path& file, int dimension) {
  text_io::check_dimension(file, dimension);
  const text_io::TextLines raw = text_io::read_lines(file);
  const auto lines = split_comments(raw.lines);
  Header header;
  const std::size_t first_section = parse_header(file, lines, header);
  const auto atom_count = header_count(header, "atoms");
  if (!atom_count) fail(file, 0, "header has no 'N atoms' line");
  if (*atom_count < 2)
    fail(file, header.at("atoms").line,
         fmt::format("header declares {} atoms, need at least 2", *atom_count));
  if (!header_count(header, "atom types")) fail(file, 0, "header has no 'M atom types' line");
  const Box box = parse_box(file, header, dimension);
  const Sections sections = parse_sections(file, lines, first_section, header);
  const auto atoms = parse_atoms(file, sections, header);
  if (dimension == 2) check_flat(file, atoms);
  const auto velocities = parse_velocities(file, sections, atoms, dimension);
  return build_state(file, box, atoms, velocities, dimension);
}

}  // namespace granflow
