#include "io/xyz.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

namespace granflow::io {
namespace text_io {

void fail(const std::filesystem::path& file, std::size_t line, std::string_view what) {
  if (line == 0) throw IoError(fmt::format("{}: {}", file.string(), what));
  throw IoError(fmt::format("{}:{}: {}", file.string(), line, what));
}

void check_dimension(const std::filesystem::path& file, int dimension) {
  if (dimension != 2 && dimension != 3)
    fail(file, 0, fmt::format("cannot read a {}D state, dimension must be 2 or 3", dimension));
}

TextLines read_lines(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, 0, "cannot open file for reading");
  TextLines t;
  constexpr std::size_t kChunk = std::size_t(1) << 20;
  std::error_code unknown_size;  // not a regular file: the buffer grows as it is read
  const auto size = std::filesystem::file_size(file, unknown_size);
  if (!unknown_size) t.text.reserve(std::size_t(size) + kChunk);  // no copy while reading
  for (std::size_t used = 0;;) {
    t.text.resize(used + kChunk);
    in.read(t.text.data() + used, std::streamsize(kChunk));
    used += std::size_t(in.gcount());
    if (!in) {
      t.text.resize(used);
      break;
    }
  }
  if (in.bad()) fail(file, 0, "read error");
  // Lines as std::getline gives them: a last line without '\n' counts, a
  // final '\n' starts none.
  const char* begin = t.text.data();
  const char* const end = begin + t.text.size();
  t.lines.reserve(std::size_t(std::count(begin, end, '\n')) + 1);
  while (begin != end) {
    const char* stop = std::find(begin, end, '\n');
    std::string_view line(begin, std::size_t(stop - begin));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);  // files from Windows
    t.lines.push_back(line);
    begin = stop == end ? end : stop + 1;
  }
  return t;
}

std::vector<std::string_view> split_whitespace(std::string_view text) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i == text.size()) return tokens;
    const std::size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    tokens.push_back(text.substr(start, i - start));
  }
}

// from_chars rejects a leading '+', which hand-written files may have.
static std::string_view drop_plus(std::string_view token) {
  if (token.size() > 1 && token[0] == '+' && token[1] != '-') token.remove_prefix(1);
  return token;
}

std::optional<double> parse_real(std::string_view token) {
  token = drop_plus(token);
  double value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc{} || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> parse_integer(std::string_view token) {
  token = drop_plus(token);
  long long value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc{} || ptr != end) return std::nullopt;
  return value;
}

std::vector<int> species_from_radius(const std::vector<double>& radius, const std::filesystem::path& file) {
  const std::set<double> distinct(radius.begin(), radius.end());
  if (distinct.size() > 2)
    fail(file, 0,
         fmt::format("found {} distinct radii (smallest {}, largest {}), a binary "
                     "mixture has at most 2",
                     distinct.size(), *distinct.begin(), *distinct.rbegin()));
  std::vector<int> species(radius.size(), 0);
  if (distinct.size() == 2)
    for (std::size_t i = 0; i < radius.size(); ++i) species[i] = radius[i] == *distinct.rbegin();
  return species;
}

}  // namespace text_io

namespace {

namespace fs = std::filesystem;
using text_io::fail;

// ---------------------------------------------------------------- writing

char species_label(int species) { return species == 0 ? 'S' : 'L'; }

// The frame's per-particle vector beside the positions: md frames carry
// velocities, aqs frames the nonaffine displacement since the previous frame.
struct VectorColumn {
  const std::vector<double>* values;  // null: positions only
  const char* name;                   // the Properties name
  const char* what;                   // for messages
};

VectorColumn per_particle_vector(const Frame& frame) {
  if (!frame.velocity.empty()) return {&frame.velocity, "velo", "velocity"};
  if (!frame.displacement.empty()) return {&frame.displacement, "displacement", "displacement"};
  return {nullptr, "", "velocity"};
}

void check_writable(const RunHeader& header, const Frame& frame) {
  const int d = header.dimension;
  if (d != 2 && d != 3) throw IoError(fmt::format("write_xyz: header dimension is {}, expected 2 or 3", d));
  const std::size_t n = header.radius.size();
  if (header.species.size() != n)
    throw IoError(
        fmt::format("write_xyz: header has {} radii but {} species, expected equal", n, header.species.size()));
  const std::size_t values = n * static_cast<std::size_t>(d);
  const auto vector_column = per_particle_vector(frame);
  if (frame.position.size() != values || (vector_column.values && vector_column.values->size() != values))
    throw IoError(
        fmt::format("write_xyz: frame has {} position and {} {} values, {} "
                    "particles in {}D need {} each",
                    frame.position.size(), vector_column.values ? vector_column.values->size() : 0, vector_column.what,
                    n, d, values));
  for (std::size_t i = 0; i < n; ++i)
    if (header.species[i] != 0 && header.species[i] != 1)
      throw IoError(fmt::format("write_xyz: particle {} has species {}, expected 0 or 1", i, header.species[i]));
}

// Appends the d components of row i of a flat N*d array, padded with z = 0.
void append_row(fmt::memory_buffer& buf, const std::vector<double>& flat, std::size_t i, int d) {
  for (int a = 0; a < 3; ++a) {
    const double value = a < d ? flat[i * d + a] : 0.0;
    fmt::format_to(std::back_inserter(buf), " {}", value);
  }
}

}  // namespace

void write_xyz(std::ostream& out, const RunHeader& header, const Frame& frame) {
  check_writable(header, frame);
  const int d = header.dimension;
  const std::size_t n = header.radius.size();
  const double length = header.box_length;
  const double offset = frame.lees_edwards_offset;
  // OVITO treats a non-periodic third cell vector of any length as 2D.
  const double a3z = d == 3 ? length : 1.0;
  const VectorColumn column = per_particle_vector(frame);
  fmt::memory_buffer buf;
  auto it = std::back_inserter(buf);
  fmt::format_to(it, "{}\n", n);
  fmt::format_to(it,
                 "Lattice=\"{} 0 0 {} {} 0 0 0 {}\" "
                 "Properties=species:S:1:pos:R:3{}:radius:R:1 pbc=\"{}\" "
                 "Time={} Step={} Strain={} LeesEdwardsOffset={}\n",
                 length, offset, length, a3z, column.values ? fmt::format(":{}:R:3", column.name) : std::string(),
                 d == 3 ? "T T T" : "T T F", frame.time, frame.step, frame.strain, offset);
  for (std::size_t i = 0; i < n; ++i) {
    buf.push_back(species_label(header.species[i]));
    append_row(buf, frame.position, i, d);
    if (column.values) append_row(buf, *column.values, i, d);
    fmt::format_to(it, " {}\n", header.radius[i]);
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!out) throw IoError("write_xyz: writing the frame to the stream failed");
}

namespace {

// ---------------------------------------------------------------- reading

using KeyValues = std::map<std::string, std::string>;  // keys lower-cased

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Where one property sits among the columns of a particle line.
struct Column {
  bool present = false;
  std::size_t offset = 0;
  std::size_t count = 0;
};

struct Columns {
  Column species, pos, velo, radius;
  std::size_t total = 0;
  std::string spec;  // for messages
};

struct Box {
  double length = 0;
  double offset = 0;
};

std::size_t parse_particle_count(const fs::path& file, const std::vector<std::string_view>& lines) {
  if (lines.empty()) fail(file, 0, "file is empty, expected the particle count on line 1");
  const auto tokens = text_io::split_whitespace(lines[0]);
  if (tokens.size() != 1) fail(file, 1, fmt::format("expected just the particle count, got '{}'", lines[0]));
  const auto n = text_io::parse_integer(tokens[0]);
  if (!n) fail(file, 1, fmt::format("particle count '{}' is not an integer", tokens[0]));
  if (*n < 2) fail(file, 1, fmt::format("particle count is {}, need at least 2", *n));
  return static_cast<std::size_t>(*n);
}

// Reads one key=value pair (value possibly "quoted") starting at text[i].
std::size_t parse_pair(const fs::path& file, std::string_view text, std::size_t i, KeyValues& out) {
  const std::size_t key_start = i;
  while (i < text.size() && text[i] != '=' && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  const std::string key = lower(text.substr(key_start, i - key_start));
  if (i == text.size() || text[i] != '=') {
    // A bare key is a flag in extended XYZ. Moved in rather than assigned
    // from the literal: GCC 12 warns -Wrestrict falsely inside
    // basic_string::assign(const char*) here (GCC bug 105329).
    out.insert_or_assign(key, std::string("T"));
    return i;
  }
  ++i;
  std::size_t value_start = i;
  if (i < text.size() && text[i] == '"') {
    value_start = ++i;
    while (i < text.size() && text[i] != '"') ++i;
    if (i == text.size()) fail(file, 2, fmt::format("value of '{}' has no closing double quote", key));
    out[key] = std::string(text.substr(value_start, i - value_start));
    return i + 1;
  }
  while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  out[key] = std::string(text.substr(value_start, i - value_start));
  return i;
}

KeyValues parse_comment_line(const fs::path& file, const std::vector<std::string_view>& lines) {
  if (lines.size() < 2) fail(file, 0, "missing line 2, expected Lattice=\"...\" Properties=...");
  const std::string_view text = lines[1];
  KeyValues out;
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i == text.size()) return out;
    i = parse_pair(file, text, i, out);
  }
}

// Checks a known property's type and width, e.g. pos must be R with d or 3 columns.
void check_property(const fs::path& file, std::string_view name, std::string_view type, std::size_t count,
                    std::string_view want_type, std::vector<std::size_t> want_counts) {
  const bool count_ok = std::find(want_counts.begin(), want_counts.end(), count) != want_counts.end();
  if (type == want_type && count_ok) return;
  std::string allowed;
  for (std::size_t c : want_counts) allowed += fmt::format("{}{}", allowed.empty() ? "" : " or ", c);
  fail(file, 2,
       fmt::format("property {}:{}:{} must be of type {} with {} columns", name, type, count, want_type, allowed));
}

Column* known_column(Columns& columns, const std::string& name) {
  if (name == "species") return &columns.species;
  if (name == "pos") return &columns.pos;
  if (name == "velo") return &columns.velo;
  if (name == "radius") return &columns.radius;
  return nullptr;
}

void check_known_property(const fs::path& file, const std::string& name, std::string_view type, std::size_t count,
                          int dimension) {
  const std::vector<std::size_t> vector_widths =
      dimension == 3 ? std::vector<std::size_t>{3} : std::vector<std::size_t>{2, 3};
  if (name == "species") check_property(file, name, type, count, "S", {1});
  if (name == "pos" || name == "velo") check_property(file, name, type, count, "R", vector_widths);
  if (name == "radius") check_property(file, name, type, count, "R", {1});
}

// Properties=name:type:count:... ; unknown properties are skipped.
Columns parse_properties(const fs::path& file, const KeyValues& kv, int dimension) {
  const auto found = kv.find("properties");
  if (found == kv.end())
    fail(file, 2, "missing Properties=..., expected e.g. Properties=species:S:1:pos:R:3:radius:R:1");
  Columns columns;
  columns.spec = found->second;
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t colon = columns.spec.find(':', start);
    fields.push_back(std::string_view(columns.spec).substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (fields.size() % 3 != 0)
    fail(file, 2, fmt::format("Properties '{}' is not a list of name:type:count triples", columns.spec));
  for (std::size_t f = 0; f < fields.size(); f += 3) {
    const std::string name = lower(fields[f]);
    const auto count = text_io::parse_integer(fields[f + 2]);
    if (!count || *count < 1)
      fail(file, 2,
           fmt::format("property '{}' has column count '{}', expected a positive "
                       "integer",
                       name, fields[f + 2]));
    check_known_property(file, name, fields[f + 1], static_cast<std::size_t>(*count), dimension);
    if (Column* column = known_column(columns, name)) {
      if (column->present) fail(file, 2, fmt::format("property '{}' appears twice", name));
      *column = Column{true, columns.total, static_cast<std::size_t>(*count)};
    }
    columns.total += static_cast<std::size_t>(*count);
  }
  if (!columns.pos.present || !columns.radius.present)
    fail(file, 2, fmt::format("Properties '{}' must include pos:R:3 and radius:R:1", columns.spec));
  return columns;
}

// Lattice="a1 a2 a3" must describe a cube (square) of side L tilted in xy only.
Box parse_lattice(const fs::path& file, const KeyValues& kv, int dimension) {
  const auto found = kv.find("lattice");
  if (found == kv.end()) fail(file, 2, "missing Lattice=\"L 0 0 offset L 0 0 0 L\" (the box)");
  const auto tokens = text_io::split_whitespace(found->second);
  if (tokens.size() != 9) fail(file, 2, fmt::format("Lattice has {} numbers, expected 9 (a1 a2 a3)", tokens.size()));
  std::array<double, 9> a{};
  for (std::size_t k = 0; k < 9; ++k) {
    const auto value = text_io::parse_real(tokens[k]);
    if (!value) fail(file, 2, fmt::format("Lattice value '{}' is not a finite number", tokens[k]));
    a[k] = *value;
  }
  const double length = a[0];
  const double tol = 1e-9 * std::abs(length);
  const auto zero = [tol](double x) { return std::abs(x) <= tol; };
  const auto is_length = [&](double x) { return std::abs(x - length) <= tol; };
  const bool a3_ok = dimension == 3 ? is_length(a[8]) : a[8] > 0;
  if (!(length > 0) || !zero(a[1]) || !zero(a[2]) || !is_length(a[4]) || !zero(a[5]) || !zero(a[6]) || !zero(a[7]) ||
      !a3_ok)
    fail(file, 2,
         fmt::format("Lattice \"{}\" is not a {} box tilted in xy, expected a1 = (L,0,0), "
                     "a2 = (offset,L,0), a3 = (0,0,{})",
                     found->second, dimension == 3 ? "cubic" : "square", dimension == 3 ? "L" : "c"));
  return Box{length, a[3]};
}

// Lees-Edwards needs x and y periodic, and z too in 3D.
void check_pbc(const fs::path& file, const KeyValues& kv, int dimension) {
  const auto found = kv.find("pbc");
  if (found == kv.end()) return;  // extended XYZ default with a Lattice: all periodic
  const auto flags = text_io::split_whitespace(found->second);
  const auto periodic = [&](std::size_t k) { return k < flags.size() && lower(flags[k]) == "t"; };
  if (flags.size() != 3 || !periodic(0) || !periodic(1) || (dimension == 3 && !periodic(2)))
    fail(file, 2,
         fmt::format("pbc=\"{}\" is not periodic where needed, expected \"{}\"", found->second,
                     dimension == 3 ? "T T T" : "T T F"));
}

// The LeesEdwardsOffset key duplicates the lattice tilt; a mismatch means a hand edit.
void check_offset_key(const fs::path& file, const KeyValues& kv, const Box& box) {
  const auto found = kv.find("leesedwardsoffset");
  if (found == kv.end()) return;
  const auto value = text_io::parse_real(found->second);
  if (!value || std::abs(*value - box.offset) > 1e-9 * box.length)
    fail(file, 2,
         fmt::format("LeesEdwardsOffset={} disagrees with the Lattice tilt a2x = {}", found->second, box.offset));
}

double real_at(const fs::path& file, std::size_t line, std::string_view what, std::string_view token) {
  const auto value = text_io::parse_real(token);
  if (!value) fail(file, line, fmt::format("{} value '{}' is not a finite number", what, token));
  return *value;
}

// Reads a pos/velo column group into row i of `flat`; in 2D a third column must be 0.
void read_vector(const fs::path& file, std::size_t line, std::string_view what,
                 const std::vector<std::string_view>& tokens, const Column& column, int d, std::vector<double>& flat,
                 std::size_t i) {
  for (std::size_t a = 0; a < column.count; ++a) {
    const double value = real_at(file, line, what, tokens[column.offset + a]);
    if (a < static_cast<std::size_t>(d))
      flat[i * d + a] = value;
    else if (value != 0)
      fail(file, line, fmt::format("{} z = {}, a 2D state needs z = 0", what, value));
  }
}

int species_of_label(const fs::path& file, std::size_t line, std::string_view label) {
  if (label == "S") return 0;
  if (label == "L") return 1;
  fail(file, line, fmt::format("species '{}' is unknown, expected S (small) or L (large)", label));
}

// Explicit labels must agree with the radii: every S smaller than every L.
void check_labels_match_radii(const fs::path& file, const InitialState& state) {
  double largest_small = -1, smallest_large = INFINITY;
  for (std::size_t i = 0; i < state.radius.size(); ++i) {
    if (state.species[i] == 0) largest_small = std::max(largest_small, state.radius[i]);
    if (state.species[i] == 1) smallest_large = std::min(smallest_large, state.radius[i]);
  }
  if (largest_small >= smallest_large)
    fail(file, 0,
         fmt::format("species S has a radius {} not below the L radius {}, expected "
                     "S to be the smaller spheres",
                     largest_small, smallest_large));
}

void read_particle(const fs::path& file, std::size_t line, std::string_view text, const Columns& columns, int d,
                   InitialState& state, std::size_t i) {
  const auto tokens = text_io::split_whitespace(text);
  if (tokens.size() != columns.total)
    fail(file, line,
         fmt::format("particle line has {} columns, Properties={} needs {}", tokens.size(), columns.spec,
                     columns.total));
  read_vector(file, line, "pos", tokens, columns.pos, d, state.position, i);
  if (columns.velo.present) read_vector(file, line, "velo", tokens, columns.velo, d, state.velocity, i);
  const double radius = real_at(file, line, "radius", tokens[columns.radius.offset]);
  if (!(radius > 0)) fail(file, line, fmt::format("radius {} must be positive", radius));
  state.radius[i] = radius;
  if (columns.species.present) state.species[i] = species_of_label(file, line, tokens[columns.species.offset]);
}

// Exactly n particle lines after line 2, then only blank lines (one frame per file).
void check_line_count(const fs::path& file, const std::vector<std::string_view>& lines, std::size_t n) {
  const std::size_t available = lines.size() - 2;
  if (available < n) fail(file, 0, fmt::format("file ends after {} particle lines, line 1 declares {}", available, n));
  for (std::size_t k = n + 2; k < lines.size(); ++k)
    if (!text_io::split_whitespace(lines[k]).empty())
      fail(file, k + 1,
           fmt::format("unexpected content after the {} particles declared on "
                       "line 1, expected a single frame",
                       n));
}

}  // namespace

InitialState read_xyz(const std::filesystem::path& file, int dimension) {
  text_io::check_dimension(file, dimension);
  const text_io::TextLines text = text_io::read_lines(file);
  const std::vector<std::string_view>& lines = text.lines;
  const std::size_t n = parse_particle_count(file, lines);
  const KeyValues kv = parse_comment_line(file, lines);
  const Columns columns = parse_properties(file, kv, dimension);
  const Box box = parse_lattice(file, kv, dimension);
  check_pbc(file, kv, dimension);
  check_offset_key(file, kv, box);
  check_line_count(file, lines, n);

  InitialState state;
  state.dimension = dimension;
  state.box_length = box.length;
  state.lees_edwards_offset = box.offset;
  state.strain = box.offset / box.length;
  state.position.assign(n * dimension, 0.0);
  state.velocity.assign(n * dimension, 0.0);  // stays zero without a velo column
  state.radius.assign(n, 0.0);
  state.species.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) read_particle(file, i + 3, lines[i + 2], columns, dimension, state, i);
  if (columns.species.present)
    check_labels_match_radii(file, state);
  else
    state.species = text_io::species_from_radius(state.radius, file);
  return state;
}

}  // namespace granflow::io
