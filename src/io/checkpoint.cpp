// Checkpoint files; see checkpoint.hpp for the layout.
#include "io/checkpoint.hpp"
#include "io/atomic_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "io/format_version.hpp"
#include "io/run_file.hpp"

namespace granflow::io {
namespace {

constexpr const char* kTableRowsPrefix = "rows_";  // attributes rows_<table> of Checkpoint::table_rows

// Per-particle vectors of d values each, stored as [N, d] datasets: where
// the reader puts each one, and where the writer reads it.
struct VectorField {
  const char* name;
  std::vector<double> Checkpoint::*member;
  std::span<const double> CheckpointArrays::*view;
};
constexpr VectorField kVectorFields[] = {
    {"position", &Checkpoint::position, &CheckpointArrays::position},
    {"velocity", &Checkpoint::velocity, &CheckpointArrays::velocity},
    {"force", &Checkpoint::force, &CheckpointArrays::force},
    {"build_position", &Checkpoint::build_position, &CheckpointArrays::build_position},
    {"reference_position", &Checkpoint::reference_position, &CheckpointArrays::reference_position},
};

struct DoubleField {
  const char* name;
  double Checkpoint::*member;
};
constexpr DoubleField kDoubleFields[] = {
    {"box_length", &Checkpoint::box_length},
    {"time", &Checkpoint::time},
    {"strain", &Checkpoint::strain},
    {"continuous_offset", &Checkpoint::continuous_offset},
    {"build_offset", &Checkpoint::build_offset},
    {"build_strain", &Checkpoint::build_strain},
    {"reference_strain", &Checkpoint::reference_strain},
};

struct CountField {
  const char* name;
  std::int64_t Checkpoint::*member;
};
constexpr CountField kCountFields[] = {
    {"step", &Checkpoint::step},
    {"frames_written", &Checkpoint::frames_written},
    {"samples_written", &Checkpoint::samples_written},
};

void validate(const Checkpoint& c, const CheckpointArrays& a, const std::string& name) {
  if (c.dimension != 2 && c.dimension != 3)
    throw IoError(fmt::format("cannot write checkpoint '{}': dimension is {}, must be 2 or 3", name, c.dimension));
  for (const auto& [field, member, view] : kVectorFields)
    if ((a.*view).size() % static_cast<std::size_t>(c.dimension) != 0)
      throw IoError(fmt::format("cannot write checkpoint '{}': {} has {} values, not a multiple of {}", name, field,
                                (a.*view).size(), c.dimension));
}

void write_contents(hid_t file, const Checkpoint& c, const CheckpointArrays& a) {
  const h5::Group g = h5::create_group(file, kCheckpointGroup);
  write_format_version(file);
  h5::write_attribute(g, "dimension", c.dimension);
  for (const auto& [table, rows] : c.table_rows) h5::write_attribute(g, kTableRowsPrefix + table, rows);
  for (const auto& [field, member] : kDoubleFields) h5::write_attribute(g, field, c.*member);
  for (const auto& [field, member] : kCountFields) h5::write_attribute(g, field, c.*member);
  h5::write_string_dataset(g, "config", c.config_toml);
  // Stored as 64- and 32-bit integers, whatever the engine holds them in.
  h5::write_dataset_as<std::int64_t>(g, "tag", {a.tag.size()}, a.tag);
  h5::write_dataset_as<int>(g, "species", {a.species.size()}, a.species);
  h5::write_dataset(g, "radius", {a.radius.size()}, a.radius);
  const auto d = static_cast<hsize_t>(c.dimension);
  for (const auto& [field, member, view] : kVectorFields)
    h5::write_dataset(g, field, {(a.*view).size() / d, d}, a.*view);
}

// Writes and closes the HDF5 file; the close must succeed, since it writes
// the metadata that makes the file readable.
void write_file(const std::filesystem::path& path, const Checkpoint& c, const CheckpointArrays& a) {
  h5::File file = h5::create_file(path, /*truncate=*/true);
  write_contents(file, c, a);
  if (!file.close()) throw IoError(fmt::format("cannot close '{}' after writing", path.string()));
}

h5::Group open_checkpoint_group(hid_t file, const std::string& name) {
  if (!h5::exists(file, kCheckpointGroup))
    throw IoError(fmt::format("'{}' has no {}: not a granflow checkpoint", name, kCheckpointGroup));
  check_format_version(file, name, "checkpoint");
  return h5::open_group(file, kCheckpointGroup);
}

// The file's 64- and 32-bit integers in the engine's narrower types; a
// value outside them is damage (check_consistent judges the rest).
template <class To, class From>
std::vector<To> narrowed(const std::vector<From>& wide, const char* field, const std::string& name) {
  std::vector<To> out(wide.size());
  for (std::size_t i = 0; i < wide.size(); ++i) {
    if (wide[i] < 0 || wide[i] > From(std::numeric_limits<To>::max()))
      throw IoError(
          fmt::format("checkpoint '{}' is damaged or was edited: {} {} at index {} is out of range; resume "
                      "from another checkpoint or start again with --overwrite",
                      name, field, wide[i], i));
    out[i] = To(wide[i]);
  }
  return out;
}

// A truncated or edited checkpoint: sizes, tags, species, radii and the
// state must agree with each other before a run continues from it.
void check_consistent(const Checkpoint& c, const std::string& name) {
  const auto bad = [&](const std::string& why) {
    throw IoError(
        fmt::format("checkpoint '{}' is damaged or was edited: {}; resume from another checkpoint or "
                    "start again with --overwrite",
                    name, why));
  };
  if (c.dimension != 2 && c.dimension != 3) bad(fmt::format("dimension {}", c.dimension));
  const std::size_t n = c.tag.size(), d = std::size_t(c.dimension);
  if (n == 0) bad("it holds no particles");
  if (c.species.size() != n) bad(fmt::format("{} tags but {} species", n, c.species.size()));
  if (c.radius.size() != n) bad(fmt::format("{} tags but {} radii", n, c.radius.size()));
  // Positions always; the other arrays are the driver's and may be absent.
  for (const auto& [field, member, view] : kVectorFields)
    if ((c.*member).size() != n * d && ((c.*member).size() != 0 || member == &Checkpoint::position))
      bad(fmt::format("{} has {} values, expected {} x {}", field, (c.*member).size(), n, d));
  std::vector<char> seen(n, 0);
  for (std::uint32_t t : c.tag) {
    if (std::size_t(t) >= n || seen[std::size_t(t)]) bad(fmt::format("the tags are not 0..{} once each", n - 1));
    seen[std::size_t(t)] = 1;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (c.species[i] != 0 && c.species[i] != 1) bad(fmt::format("species {} of tag {}", c.species[i], c.tag[i]));
    if (!(std::isfinite(c.radius[i]) && c.radius[i] > 0))
      bad(fmt::format("radius {} of tag {}", c.radius[i], c.tag[i]));
  }
  if (!(std::isfinite(c.box_length) && c.box_length > 0)) bad(fmt::format("box_length {}", c.box_length));
  if (c.step < 0 || c.frames_written < 0 || c.samples_written < 0) bad("negative counters");
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint, const CheckpointArrays& arrays) {
  validate(checkpoint, arrays, path.string());
  write_atomically(path, [&](const std::filesystem::path& tmp) { write_file(tmp, checkpoint, arrays); });
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string name = path.string();
  const h5::File file = h5::open_file(path, /*writable=*/false);
  const h5::Group g = open_checkpoint_group(file, name);
  Checkpoint c;
  c.dimension = h5::read_attribute<int>(g, "dimension");
  for (const auto& [field, member] : kDoubleFields) c.*member = h5::read_attribute<double>(g, field);
  for (const auto& [field, member] : kCountFields) c.*member = h5::read_attribute<std::int64_t>(g, field);
  c.config_toml = h5::read_string_dataset(g, "config");
  c.tag = narrowed<std::uint32_t>(h5::read_all<std::int64_t>(g, "tag"), "tag", name);
  c.species = narrowed<std::uint8_t>(h5::read_all<int>(g, "species"), "species", name);
  c.radius = h5::read_all<double>(g, "radius");
  for (const auto& [field, member, view] : kVectorFields) c.*member = h5::read_all<double>(g, field);
  const std::string prefix = kTableRowsPrefix;
  for (const std::string& attr : h5::attribute_names(g))
    if (attr.rfind(prefix, 0) == 0)
      c.table_rows.emplace_back(attr.substr(prefix.size()), h5::read_attribute<std::int64_t>(g, attr));
  check_consistent(c, name);
  return c;
}

// Declared in run_file.hpp; lives here with the checkpoint layout it tests.
bool is_checkpoint_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  h5::silence_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0) return false;
  const h5::File file = h5::open_file(path, /*writable=*/false);
  return h5::exists(file, kCheckpointGroup);
}

}  // namespace granflow::io
