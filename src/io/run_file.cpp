// H5MD 1.1 run files; see run_file.hpp for the layout.
#include "io/run_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <string_view>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/checkpoint.hpp"
#include "io/format_version.hpp"

namespace granflow::io {
namespace {

constexpr std::size_t kSampleBlock = 1024;  // samples buffered before a write
constexpr hsize_t kSeriesChunk = 1024;      // rows per chunk of /granflow/series
constexpr hsize_t kFrameChunk = 64;         // rows per chunk of small per-frame data
const std::string kParticles = "/particles/all";
const std::string kSeries = "/granflow/series";
const std::string kProvenance = "/granflow/provenance";

// Provenance attributes granflow writes itself; header.provenance may not
// reuse them, so reading the header back gives exactly what was written.
constexpr std::string_view kReservedProvenance[] = {"mode", "hdf5_version"};
const std::string kResumes = kProvenance + "/resumes";

// The StateObservables members that are one number or a d x d tensor.
struct ScalarMember {
  const char* name;
  double StateObservables::*member;
};
constexpr ScalarMember kScalarMembers[] = {
    {"potential_energy", &StateObservables::potential_energy},
    {"kinetic_energy", &StateObservables::kinetic_energy},
    {"pressure", &StateObservables::pressure},
    {"shear_stress", &StateObservables::shear_stress},
    {"coordination", &StateObservables::coordination},
    {"coordination_no_rattlers", &StateObservables::coordination_no_rattlers},
};
struct TensorMember {
  const char* name;
  std::vector<double> StateObservables::*member;
};
constexpr TensorMember kTensorMembers[] = {
    {"pressure_tensor", &StateObservables::pressure_tensor},
    {"pressure_tensor_kinetic", &StateObservables::pressure_tensor_kinetic},
    {"pressure_tensor_elastic", &StateObservables::pressure_tensor_elastic},
    {"pressure_tensor_damping", &StateObservables::pressure_tensor_damping},
};

// One H5MD time-dependent element {value, step, time} with one entry per
// frame, and how that entry maps to a Frame. One table drives creating,
// writing, reading and truncating, so the four cannot drift apart.
struct FrameElement {
  std::string path;
  std::vector<hsize_t> row;  // shape of one frame's value
  hsize_t chunk_rows;
  // The frame's own array, or the value built in `scratch` (no copy of a
  // frame's particle arrays while it is written).
  std::function<const std::vector<double>&(const Frame&, std::vector<double>& scratch)> get;
  std::function<void(Frame&, std::vector<double>&&)> set;
  // A particle array the frame may hand over as rows instead (then written
  // in blocks of kRowBlock particles).
  ParticleRows Frame::*rows = nullptr;
};

// Particles per block of a frame array given as rows: the writer's only
// buffer for it (96 KB in 3D).
constexpr std::int64_t kRowBlock = 4096;

// Lattice vectors as rows; the sheared a2 carries the Lees-Edwards offset.
std::vector<double> box_edges(int d, double box_length, double offset) {
  std::vector<double> m(static_cast<std::size_t>(d * d), 0.0);
  for (int i = 0; i < d; ++i) m[i * d + i] = box_length;
  m[1 * d + 0] = offset;
  return m;
}

FrameElement frame_scalar(const std::string& path, double Frame::*member) {
  return {path,
          {},
          kFrameChunk,
          [member](const Frame& f, std::vector<double>& v) -> const std::vector<double>& { return v = {f.*member}; },
          [member](Frame& f, std::vector<double>&& v) { f.*member = v.at(0); }};
}

FrameElement frame_array(const std::string& path, std::vector<hsize_t> row, hsize_t chunk_rows,
                         std::vector<double> Frame::*member, ParticleRows Frame::*rows = nullptr) {
  return {path,
          std::move(row),
          chunk_rows,
          [member](const Frame& f, std::vector<double>&) -> const std::vector<double>& { return f.*member; },
          [member](Frame& f, std::vector<double>&& v) { f.*member = std::move(v); },
          rows};
}

// The datasets of each frame element: H5MD's value and step, and time where
// the driver has one.
std::vector<std::string> element_parts(const RunContents& contents) {
  std::vector<std::string> parts{"/value", "/step"};
  if (contents.time) parts.push_back("/time");
  return parts;
}

std::vector<FrameElement> frame_elements(int d, std::int64_t particles, double box_length,
                                         const RunContents& contents) {
  const auto ud = static_cast<hsize_t>(d);
  const auto n = static_cast<hsize_t>(particles);
  std::vector<FrameElement> elements;
  elements.push_back({kParticles + "/box/edges",
                      {ud, ud},
                      kFrameChunk,
                      [d, box_length](const Frame& f, std::vector<double>& v) -> const std::vector<double>& {
                        return v = box_edges(d, box_length, f.lees_edwards_offset);
                      },
                      [](Frame&, std::vector<double>&&) {}});  // the offset is read from its observable
  // One frame per chunk: frames are large and read one at a time.
  elements.push_back(frame_array(kParticles + "/position", {n, ud}, 1, &Frame::position, &Frame::position_rows));
  if (contents.velocity)
    elements.push_back(frame_array(kParticles + "/velocity", {n, ud}, 1, &Frame::velocity, &Frame::velocity_rows));
  if (contents.displacement)
    elements.push_back(frame_array(kParticles + "/displacement", {n, ud}, 1, &Frame::displacement));
  elements.push_back(frame_scalar("/observables/strain", &Frame::strain));
  elements.push_back(frame_scalar("/observables/lees_edwards_offset", &Frame::lees_edwards_offset));
  for (const auto& [name, member] : kScalarMembers) {
    elements.push_back({std::string("/observables/") + name,
                        {},
                        kFrameChunk,
                        [m = member](const Frame& f, std::vector<double>& v) -> const std::vector<double>& {
                          return v = {f.observables.*m};
                        },
                        [m = member](Frame& f, std::vector<double>&& v) { f.observables.*m = v.at(0); }});
  }
  for (const auto& [name, member] : kTensorMembers) {
    elements.push_back(
        {std::string("/observables/") + name,
         {ud, ud},
         kFrameChunk,
         [m = member](const Frame& f, std::vector<double>&) -> const std::vector<double>& { return f.observables.*m; },
         [m = member](Frame& f, std::vector<double>&& v) { f.observables.*m = std::move(v); }});
  }
  return elements;
}

// One double-valued column of /granflow/series (step is int64, handled apart).
struct SeriesField {
  std::string name;
  std::size_t width;                                             // values per sample
  std::function<void(const Sample&, std::vector<double>&)> put;  // appends
  std::function<void(Sample&, const double*)> take;
};

std::vector<SeriesField> series_fields(int d, const RunContents& contents) {
  std::vector<SeriesField> fields;
  if (contents.time)
    fields.push_back({"time", 1, [](const Sample& s, std::vector<double>& out) { out.push_back(s.time); },
                      [](Sample& s, const double* v) { s.time = *v; }});
  fields.push_back({"strain", 1, [](const Sample& s, std::vector<double>& out) { out.push_back(s.strain); },
                    [](Sample& s, const double* v) { s.strain = *v; }});
  for (const auto& [name, member] : kScalarMembers) {
    fields.push_back({name, 1,
                      [m = member](const Sample& s, std::vector<double>& out) { out.push_back(s.observables.*m); },
                      [m = member](Sample& s, const double* v) { s.observables.*m = *v; }});
  }
  const auto dd = static_cast<std::size_t>(d * d);
  fields.push_back({"pressure_tensor", dd,
                    [](const Sample& s, std::vector<double>& out) {
                      out.insert(out.end(), s.observables.pressure_tensor.begin(), s.observables.pressure_tensor.end());
                    },
                    [dd](Sample& s, const double* v) { s.observables.pressure_tensor.assign(v, v + dd); }});
  return fields;
}

std::vector<hsize_t> series_row(const SeriesField& field, int d) {
  if (field.width == 1) return {};
  return {static_cast<hsize_t>(d), static_cast<hsize_t>(d)};
}

// ---- creating ------------------------------------------------------------

std::optional<std::string> provenance_value(const RunHeader& header, std::string_view key) {
  for (const auto& [name, value] : header.provenance)
    if (name == key) return value;
  return std::nullopt;
}

std::string user_name() {
  const char* user = std::getenv("USER");
  return user && *user ? user : "granflow user";
}

void validate_header(const RunHeader& h, const std::string& name) {
  auto refuse = [&](const std::string& why) {
    throw IoError(fmt::format("cannot create run file '{}': {}", name, why));
  };
  if (h.dimension != 2 && h.dimension != 3) refuse(fmt::format("dimension is {}, must be 2 or 3", h.dimension));
  if (h.species.empty()) refuse("the header has no particles");
  if (h.species.size() != h.radius.size())
    refuse(fmt::format("{} species but {} radii", h.species.size(), h.radius.size()));
  if (!(std::isfinite(h.box_length) && h.box_length > 0))
    refuse(fmt::format("box length {} is not positive", h.box_length));
  for (std::size_t i = 0; i < h.provenance.size(); ++i) {
    const std::string& key = h.provenance[i].first;
    for (std::string_view reserved : kReservedProvenance)
      if (key == reserved) refuse(fmt::format("provenance name '{}' is reserved", key));
    for (std::size_t j = 0; j < i; ++j)
      if (h.provenance[j].first == key) refuse(fmt::format("provenance name '{}' is repeated", key));
  }
}

void write_h5md_metadata(hid_t file, const RunHeader& header) {
  const h5::Group h5md = h5::create_group(file, "/h5md");
  h5::write_attribute(h5md, "version", std::vector<int>{1, 1});
  const h5::Group author = h5::create_group(h5md, "author");
  h5::write_attribute(author, "name", user_name());
  const h5::Group creator = h5::create_group(h5md, "creator");
  h5::write_attribute(creator, "name", std::string("granflow"));
  h5::write_attribute(creator, "version", provenance_value(header, "code_version").value_or("unknown"));
}

void write_particle_constants(hid_t file, const RunHeader& header) {
  const h5::Group box = h5::create_group(file, kParticles + "/box");
  h5::write_attribute(box, "dimension", header.dimension);
  h5::write_attribute(box, "boundary",
                      std::vector<std::string>(static_cast<std::size_t>(header.dimension), "periodic"));
  const hsize_t n = header.species.size();
  h5::write_dataset(file, kParticles + "/species", {n}, header.species);
  h5::write_dataset(file, kParticles + "/radius", {n}, header.radius);
}

void create_frame_element(hid_t file, const FrameElement& element, const RunContents& contents) {
  const h5::Group group = h5::create_group(file, element.path);
  h5::create_extendible<double>(group, "value", element.row, element.chunk_rows);
  h5::create_extendible<std::int64_t>(group, "step", {}, kFrameChunk);
  if (contents.time) h5::create_extendible<double>(group, "time", {}, kFrameChunk);
}

void describe(hid_t file, const std::string& path, const std::string& text) {
  h5::write_attribute(h5::open_group(file, path), "description", text);
}

void create_series(hid_t file, int d, const RunContents& contents) {
  const h5::Group series = h5::create_group(file, kSeries);
  h5::create_extendible<std::int64_t>(series, "step", {}, kSeriesChunk);
  for (const SeriesField& field : series_fields(d, contents))
    h5::create_extendible<double>(series, field.name, series_row(field, d), kSeriesChunk);
}

void write_provenance(hid_t file, const RunHeader& header) {
  const h5::Group group = h5::create_group(file, kProvenance, /*track_attribute_order=*/true);
  h5::write_string_dataset(group, "config", header.config_toml);
  h5::write_attribute(group, "mode", header.mode);
  h5::write_attribute(group, "hdf5_version", h5::library_version());
  for (const auto& [name, value] : header.provenance) h5::write_attribute(group, name, value);
  h5::write_attribute(h5::open_group(file, "/granflow"), "box_length", header.box_length);
}

void write_layout(hid_t file, const RunHeader& header) {
  write_h5md_metadata(file, header);
  write_particle_constants(file, header);
  const auto n = static_cast<std::int64_t>(header.species.size());
  for (const FrameElement& element : frame_elements(header.dimension, n, header.box_length, header.contents))
    create_frame_element(file, element, header.contents);
  describe(file, kParticles + "/position", "positions wrapped into the Lees-Edwards box");
  if (header.contents.velocity)
    describe(file, kParticles + "/velocity",
             "nonaffine velocity: particle velocity minus the affine shear flow (rate * y along x)");
  if (header.contents.displacement)
    describe(
        file, kParticles + "/displacement",
        "nonaffine displacement since the previous frame: displacement minus the affine strain (dgamma * y along x)");
  describe(file, kParticles + "/box/edges", "rows are the lattice vectors; a2 = (lees_edwards_offset, L[, 0])");
  create_series(file, header.dimension, header.contents);
  write_provenance(file, header);
  write_format_version(file);
}

// ---- opening -------------------------------------------------------------

// Refuses files that lack the run layout, naming the first missing object.
void require_run_layout(hid_t file, const std::string& name) {
  const std::string position = kParticles + "/position";
  if (h5::exists(file, kCheckpointGroup) && !h5::exists(file, position))
    throw IoError(fmt::format("'{}' is a granflow checkpoint, not a run file", name));
  const std::string required[] = {"/h5md",     kParticles + "/box", position, kParticles + "/species",
                                  kProvenance, kSeries + "/step"};
  for (const std::string& path : required)
    if (!h5::exists(file, path)) throw IoError(fmt::format("'{}' has no {}: not a granflow run file", name, path));
  check_format_version(file, name, "run file");
}

// What the file's frames and series hold, from the datasets present.
RunContents read_contents(hid_t file) {
  RunContents c;
  c.velocity = h5::exists(file, kParticles + "/velocity");
  c.displacement = h5::exists(file, kParticles + "/displacement");
  c.time = h5::exists(file, kParticles + "/position/time");
  return c;
}

struct RunShape {
  int dimension;
  std::int64_t particles;
  double box_length;
  RunContents contents;
};

RunShape read_shape(hid_t file, const std::string& name) {
  RunShape s{};
  s.contents = read_contents(file);
  s.dimension = h5::read_attribute<int>(h5::open_group(file, kParticles + "/box"), "dimension");
  if (s.dimension != 2 && s.dimension != 3)
    throw IoError(fmt::format("'{}': box dimension is {}, must be 2 or 3", name, s.dimension));
  s.particles = static_cast<std::int64_t>(h5::rows(h5::open_dataset(file, kParticles + "/species")));
  s.box_length = h5::read_attribute<double>(h5::open_group(file, "/granflow"), "box_length");
  return s;
}

hsize_t rows(hid_t file, const std::string& path) { return h5::rows(h5::open_dataset(file, path)); }

// Frames fully present: the shortest of every element's value/step/time.
std::int64_t complete_frames(hid_t file, const std::vector<FrameElement>& elements, const RunContents& contents) {
  hsize_t count = rows(file, elements.front().path + "/value");
  for (const FrameElement& e : elements)
    for (const std::string& part : element_parts(contents)) count = std::min(count, rows(file, e.path + part));
  return static_cast<std::int64_t>(count);
}

std::int64_t complete_samples(hid_t file, int d, const RunContents& contents) {
  hsize_t count = rows(file, kSeries + "/step");
  for (const SeriesField& field : series_fields(d, contents))
    count = std::min(count, rows(file, kSeries + "/" + field.name));
  return static_cast<std::int64_t>(count);
}

void check_keep(const std::string& name, const char* what, std::int64_t keep, std::int64_t have) {
  if (keep < 0 || keep > have)
    throw IoError(
        fmt::format("cannot resume '{}': it has {} {}, cannot keep {} "
                    "(is the checkpoint from this run?)",
                    name, have, what, keep));
}

void truncate_frames(hid_t file, const std::vector<FrameElement>& elements, const RunContents& contents,
                     std::int64_t keep) {
  for (const FrameElement& e : elements)
    for (const std::string& part : element_parts(contents))
      h5::resize_rows(h5::open_dataset(file, e.path + part), static_cast<hsize_t>(keep));
}

void truncate_series(hid_t file, int d, const RunContents& contents, std::int64_t keep) {
  h5::resize_rows(h5::open_dataset(file, kSeries + "/step"), static_cast<hsize_t>(keep));
  for (const SeriesField& field : series_fields(d, contents))
    h5::resize_rows(h5::open_dataset(file, kSeries + "/" + field.name), static_cast<hsize_t>(keep));
}

// Grows the dataset to hold row `index` and writes it there; writing at an
// explicit index keeps every dataset aligned with the frame counter.
template <h5::Number T>
void put_row(hid_t file, const std::string& path, hsize_t index, const T* data) {
  const h5::Dataset dset = h5::open_dataset(file, path);
  h5::resize_rows(dset, index + 1);
  h5::write_rows(dset, index, data, 1);
}

// The same for a frame's particle array given as rows (n of d values), in
// blocks of kRowBlock particles.
void put_row_blocks(hid_t file, const std::string& path, hsize_t index, const ParticleRows& rows, std::int64_t n,
                    int d) {
  const h5::Dataset dset = h5::open_dataset(file, path);
  h5::resize_rows(dset, index + 1);
  std::vector<double> block(static_cast<std::size_t>(std::min(n, kRowBlock) * d));
  for (std::int64_t first = 0; first < n; first += kRowBlock) {
    const std::int64_t count = std::min(kRowBlock, n - first);
    rows(first, count, block.data());
    h5::write_rows(dset, index, block.data(), 1, static_cast<hsize_t>(first), static_cast<hsize_t>(count));
  }
}

template <h5::Number T>
void put_rows(hid_t file, const std::string& path, hsize_t first, const std::vector<T>& data, hsize_t count) {
  const h5::Dataset dset = h5::open_dataset(file, path);
  h5::resize_rows(dset, first + count);
  h5::write_rows(dset, first, data.data(), count);
}

// ---- driver tables ---------------------------------------------------------

std::string table_path(const std::string& table) { return "/granflow/" + table; }

// A table's column names, kept as one comma-separated attribute.
std::vector<std::string> table_columns(hid_t file, const std::string& path) {
  std::vector<std::string> out;
  const std::string all = h5::read_attribute<std::string>(h5::open_group(file, path), "columns");
  for (std::size_t b = 0; b < all.size();) {
    const std::size_t e = std::min(all.find(',', b), all.size());
    out.push_back(all.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

// Rows present in every column of a table (0 when it does not exist yet).
std::int64_t table_length(hid_t file, const std::string& table) {
  const std::string path = table_path(table);
  if (!h5::exists(file, path)) return 0;
  std::int64_t n = -1;
  for (const std::string& column : table_columns(file, path)) {
    const auto r = static_cast<std::int64_t>(rows(file, path + "/" + column));
    n = n < 0 ? r : std::min(n, r);
  }
  return std::max<std::int64_t>(n, 0);
}

void truncate_table(hid_t file, const std::string& table, std::int64_t keep, const std::string& name) {
  const std::string path = table_path(table);
  if (!h5::exists(file, path)) {
    if (keep != 0)
      throw IoError(fmt::format("cannot resume '{}': its checkpoint needs {} rows of {} it lacks", name, keep, path));
    return;
  }
  check_keep(name, path.c_str(), keep, table_length(file, table));
  for (const std::string& column : table_columns(file, path))
    h5::resize_rows(h5::open_dataset(file, path + "/" + column), static_cast<hsize_t>(keep));
}

void append_resume(hid_t file, const ResumeRecord& r) {
  const h5::Group resumes = h5::exists(file, kResumes)
                                ? h5::open_group(file, kResumes)
                                : h5::create_group(file, kResumes, /*track_attribute_order=*/true);
  const std::string key = std::to_string(h5::attribute_names(resumes).size() / 3 + 1);
  h5::write_attribute(resumes, key + "_time", r.time);
  h5::write_attribute(resumes, key + "_command_line", r.command_line);
  h5::write_attribute(resumes, key + "_threads", std::to_string(r.threads));
}

}  // namespace

// ---- RunFileWriter -------------------------------------------------------

RunFileWriter::RunFileWriter(std::string name, int dimension, std::int64_t particles, double box_length,
                             RunContents contents, std::int64_t frames, std::int64_t samples)
    : name_(std::move(name)),
      dimension_(dimension),
      particles_(particles),
      box_length_(box_length),
      contents_(contents),
      frames_(frames),
      samples_on_disk_(samples) {
  pending_.reserve(kSampleBlock);
}

template <class Write>
void RunFileWriter::writing(Write&& write) {
  file_ = h5::open_file(name_, /*writable=*/true);
  try {
    write();
    h5::check(H5Fflush(file_, H5F_SCOPE_GLOBAL), file_, "cannot flush");
  } catch (...) {
    file_.close();
    throw;
  }
  if (!file_.close()) throw IoError(fmt::format("cannot close '{}'", name_));
}

RunFileWriter RunFileWriter::create(const std::filesystem::path& path, const RunHeader& header, bool overwrite) {
  const std::string name = path.string();
  validate_header(header, name);
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec))
    throw IoError(fmt::format("'{}' exists; pass --overwrite or --resume", name));
  h5::File file = h5::create_file(path, overwrite);
  try {
    write_layout(file, header);
    h5::check(H5Fflush(file, H5F_SCOPE_GLOBAL), file, "cannot flush");
  } catch (...) {
    file.close();
    std::filesystem::remove(path, ec);  // no half-written run file
    throw;
  }
  if (!file.close()) throw IoError(fmt::format("cannot close '{}'", name));
  return RunFileWriter(name, header.dimension, static_cast<std::int64_t>(header.species.size()), header.box_length,
                       header.contents, 0, 0);
}

RunFileWriter RunFileWriter::reopen(const std::filesystem::path& path, const Checkpoint& at,
                                    const ResumeRecord& resume) {
  const std::string name = path.string();
  h5::File file = h5::open_file(path, /*writable=*/true);
  require_run_layout(file, name);
  const RunShape s = read_shape(file, name);
  const auto elements = frame_elements(s.dimension, s.particles, s.box_length, s.contents);
  check_keep(name, "frames", at.frames_written, complete_frames(file, elements, s.contents));
  check_keep(name, "samples", at.samples_written, complete_samples(file, s.dimension, s.contents));
  truncate_frames(file, elements, s.contents, at.frames_written);
  truncate_series(file, s.dimension, s.contents, at.samples_written);
  for (const auto& [table, keep] : at.table_rows) truncate_table(file, table, keep, name);
  append_resume(file, resume);
  h5::check(H5Fflush(file, H5F_SCOPE_GLOBAL), file, "cannot flush");
  if (!file.close()) throw IoError(fmt::format("cannot close '{}'", name));
  RunFileWriter w(name, s.dimension, s.particles, s.box_length, s.contents, at.frames_written, at.samples_written);
  for (const auto& [table, keep] : at.table_rows) w.table_rows_[table] = keep;
  return w;
}

RunFileWriter& RunFileWriter::operator=(RunFileWriter&& other) noexcept {
  if (this != &other) {
    close_quietly();
    name_ = std::move(other.name_);
    dimension_ = other.dimension_;
    particles_ = other.particles_;
    box_length_ = other.box_length_;
    contents_ = other.contents_;
    frames_ = other.frames_;
    samples_on_disk_ = other.samples_on_disk_;
    pending_ = std::move(other.pending_);
    pending_rows_ = std::move(other.pending_rows_);
    table_rows_ = std::move(other.table_rows_);
    other.name_.clear();
  }
  return *this;
}

RunFileWriter::~RunFileWriter() { close_quietly(); }

void RunFileWriter::close_quietly() noexcept {
  if (name_.empty()) return;  // moved from
  try {
    flush();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granflow: warning: %s\n", e.what());
  } catch (...) {
  }
}

void RunFileWriter::write_frame(const Frame& frame) {
  const auto elements = frame_elements(dimension_, particles_, box_length_, contents_);
  // Check every entry before writing any, so a bad frame leaves the file as it was.
  // (Rows are made to the row's size, so only whole arrays are checked.)
  const auto given_as_rows = [&frame](const FrameElement& e) { return e.rows && frame.*e.rows; };
  std::vector<std::vector<double>> scratch(elements.size());
  std::vector<const std::vector<double>*> values;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const FrameElement& e = elements[i];
    values.push_back(given_as_rows(e) ? nullptr : &e.get(frame, scratch[i]));
    const hsize_t expected = h5::element_count(e.row);
    if (values.back() && values.back()->size() != expected)
      throw IoError(fmt::format("'{}': frame at step {}: {} needs {} values, got {}", name_, frame.step, e.path,
                                expected, values.back()->size()));
  }
  const auto index = static_cast<hsize_t>(frames_);
  writing([&] {
    write_pending();  // the file then holds everything up to this frame
    for (std::size_t i = 0; i < elements.size(); ++i) {
      if (given_as_rows(elements[i]))
        put_row_blocks(file_, elements[i].path + "/value", index, frame.*elements[i].rows, particles_, dimension_);
      else
        put_row(file_, elements[i].path + "/value", index, values[i]->data());
      put_row(file_, elements[i].path + "/step", index, &frame.step);
      if (contents_.time) put_row(file_, elements[i].path + "/time", index, &frame.time);
    }
  });
  ++frames_;
}

void RunFileWriter::append_sample(const Sample& sample) {
  const auto dd = static_cast<std::size_t>(dimension_ * dimension_);
  if (sample.observables.pressure_tensor.size() != dd)
    throw IoError(fmt::format("'{}': sample at step {}: pressure_tensor needs {} values, got {}", name_, sample.step,
                              dd, sample.observables.pressure_tensor.size()));
  pending_.push_back(sample);
  if (pending_.size() >= kSampleBlock) flush();
}

void RunFileWriter::append_table_row(const std::string& table, const TableRow& row) {
  const std::string path = table_path(table);
  for (const auto& c : row.values)
    if (c.data.size() != h5::element_count(c.shape))
      throw IoError(fmt::format("'{}': {}/{} needs {} values per row, got {}", name_, path, c.name,
                                h5::element_count(c.shape), c.data.size()));
  pending_rows_.emplace_back(table, row);
  ++table_rows_[table];
  if (pending_rows_.size() >= kSampleBlock) flush();
}

void RunFileWriter::write_table_row(const std::string& table, const TableRow& row, hsize_t index) {
  const std::string path = table_path(table);
  if (!h5::exists(file_, path)) {
    const h5::Group g = h5::create_group(file_, path);
    std::vector<std::string> columns;
    for (const auto& c : row.counts) {
      h5::create_extendible<std::int64_t>(g, c.name, {}, kFrameChunk);
      columns.push_back(c.name);
    }
    for (const auto& c : row.values) {
      h5::create_extendible<double>(g, c.name, c.shape, c.shape.empty() ? kFrameChunk : 1);
      columns.push_back(c.name);
      if (!c.unit.empty()) h5::write_attribute(h5::open_dataset(g, c.name), "unit", c.unit);
    }
    h5::write_attribute(g, "columns", fmt::format("{}", fmt::join(columns, ",")));
  }
  for (const auto& c : row.counts) put_row(file_, path + "/" + c.name, index, &c.value);
  for (const auto& c : row.values) put_row(file_, path + "/" + c.name, index, c.data.data());
}

std::vector<std::pair<std::string, std::int64_t>> RunFileWriter::table_rows() const {
  return {table_rows_.begin(), table_rows_.end()};
}

std::int64_t RunFileWriter::table_rows(const std::string& table) const {
  const auto it = table_rows_.find(table);
  return it == table_rows_.end() ? 0 : it->second;
}

void RunFileWriter::write_pending() {
  // Rows are numbered from the counts, which already include the pending ones.
  std::map<std::string, std::int64_t> next;
  for (const auto& [table, row] : pending_rows_) ++next[table];
  for (auto& [table, pending] : next) pending = table_rows_[table] - pending;
  for (const auto& [table, row] : pending_rows_) write_table_row(table, row, static_cast<hsize_t>(next[table]++));
  pending_rows_.clear();
  if (pending_.empty()) return;
  const auto first = static_cast<hsize_t>(samples_on_disk_);
  const hsize_t count = pending_.size();
  std::vector<std::int64_t> steps;
  for (const Sample& s : pending_) steps.push_back(s.step);
  put_rows(file_, kSeries + "/step", first, steps, count);
  for (const SeriesField& field : series_fields(dimension_, contents_)) {
    std::vector<double> column;
    column.reserve(count * field.width);
    for (const Sample& s : pending_) field.put(s, column);
    put_rows(file_, kSeries + "/" + field.name, first, column, count);
  }
  samples_on_disk_ += static_cast<std::int64_t>(count);
  pending_.clear();
}

void RunFileWriter::flush() {
  if (pending_.empty() && pending_rows_.empty()) return;
  writing([this] { write_pending(); });
}

// ---- RunFileReader -------------------------------------------------------

RunFileReader::RunFileReader(const std::filesystem::path& path)
    : file_(h5::open_file(path, /*writable=*/false)), name_(path.string()) {
  require_run_layout(file_, name_);
  const RunShape s = read_shape(file_, name_);
  dimension_ = s.dimension;
  particles_ = s.particles;
  box_length_ = s.box_length;
  contents_ = s.contents;
}

void RunFileReader::require(const RunContents& needed, const std::string& by) const {
  const auto missing = [&](const char* what) {
    throw IoError(fmt::format("'{}' holds no {} (a {} run file){}", name_, what, header_mode(),
                              by.empty() ? "" : ": " + by + " needs it"));
  };
  if (needed.velocity && !contents_.velocity) missing("/particles/all/velocity");
  if (needed.displacement && !contents_.displacement) missing("/particles/all/displacement");
  if (needed.time && !contents_.time) missing("time");
}

std::string RunFileReader::header_mode() const {
  return h5::read_attribute<std::string>(h5::open_group(file_, kProvenance), "mode");
}

RunHeader RunFileReader::header() const {
  RunHeader h;
  h.dimension = dimension_;
  h.box_length = box_length_;
  h.contents = contents_;
  h.species = h5::read_all<int>(file_, kParticles + "/species");
  h.radius = h5::read_all<double>(file_, kParticles + "/radius");
  if (h.species.size() != std::size_t(particles_) || h.radius.size() != std::size_t(particles_))
    throw IoError(fmt::format("'{}': {}/species has {} entries and {}/radius {}; both must have one per particle ({})",
                              name_, kParticles, h.species.size(), kParticles, h.radius.size(), particles_));
  const h5::Group provenance = h5::open_group(file_, kProvenance);
  h.config_toml = h5::read_string_dataset(provenance, "config");
  h.mode = h5::read_attribute<std::string>(provenance, "mode");
  for (const std::string& key : h5::attribute_names(provenance)) {
    bool reserved = false;
    for (std::string_view r : kReservedProvenance) reserved = reserved || key == r;
    if (!reserved) h.provenance.emplace_back(key, h5::read_attribute<std::string>(provenance, key));
  }
  return h;
}

std::vector<ResumeRecord> RunFileReader::resumes() const {
  std::vector<ResumeRecord> out;
  if (!h5::exists(file_, kResumes)) return out;
  const h5::Group g = h5::open_group(file_, kResumes);
  const std::size_t n = h5::attribute_names(g).size() / 3;
  for (std::size_t k = 1; k <= n; ++k) {
    const std::string key = std::to_string(k);
    ResumeRecord r;
    r.time = h5::read_attribute<std::string>(g, key + "_time");
    r.command_line = h5::read_attribute<std::string>(g, key + "_command_line");
    r.threads = std::stoi(h5::read_attribute<std::string>(g, key + "_threads"));
    out.push_back(r);
  }
  return out;
}

std::int64_t RunFileReader::frame_count() const {
  return static_cast<std::int64_t>(rows(file_, kParticles + "/position/value"));
}

Frame RunFileReader::frame(std::int64_t index) const {
  const std::int64_t count = frame_count();
  const std::int64_t at = index < 0 ? index + count : index;
  if (count == 0) throw IoError(fmt::format("'{}' has no frames", name_));
  if (at < 0 || at >= count)
    throw IoError(
        fmt::format("'{}': frame {} out of range; valid are 0..{} or -{}..-1", name_, index, count - 1, count));
  const auto row = static_cast<hsize_t>(at);
  Frame frame;
  for (FrameElement& e : frame_elements(dimension_, particles_, box_length_, contents_)) {
    std::vector<double> values = h5::read_rows<double>(h5::open_dataset(file_, e.path + "/value"), row, 1);
    if (values.size() != h5::element_count(e.row))
      throw IoError(fmt::format("'{}': {}/value has {} values per frame, expected {}", name_, e.path, values.size(),
                                h5::element_count(e.row)));
    e.set(frame, std::move(values));
  }
  const std::string position = kParticles + "/position";
  frame.step = h5::read_rows<std::int64_t>(h5::open_dataset(file_, position + "/step"), row, 1).at(0);
  frame.time = contents_.time ? h5::read_rows<double>(h5::open_dataset(file_, position + "/time"), row, 1).at(0)
                              : std::numeric_limits<double>::quiet_NaN();
  return frame;
}

std::vector<Sample> RunFileReader::samples() const {
  const auto steps = h5::read_all<std::int64_t>(file_, kSeries + "/step");
  std::vector<Sample> samples(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    samples[i].step = steps[i];
    if (!contents_.time) samples[i].time = std::numeric_limits<double>::quiet_NaN();
  }
  for (const SeriesField& field : series_fields(dimension_, contents_)) {
    const std::string path = kSeries + "/" + field.name;
    const auto values = h5::read_all<double>(file_, path);
    if (values.size() != samples.size() * field.width)
      throw IoError(fmt::format("'{}': {} has {} values, expected {} ({} samples)", name_, path, values.size(),
                                samples.size() * field.width, samples.size()));
    for (std::size_t i = 0; i < samples.size(); ++i) field.take(samples[i], &values[i * field.width]);
  }
  return samples;
}

bool RunFileReader::has_table(const std::string& table) const { return h5::exists(file_, table_path(table)); }

std::vector<double> RunFileReader::table_column(const std::string& table, const std::string& column) const {
  const std::string path = table_path(table) + "/" + column;
  if (!h5::exists(file_, path)) throw IoError(fmt::format("'{}' has no {}", name_, path));
  return h5::read_all<double>(file_, path);
}

std::vector<std::int64_t> RunFileReader::table_counts(const std::string& table, const std::string& column) const {
  const std::string path = table_path(table) + "/" + column;
  if (!h5::exists(file_, path)) throw IoError(fmt::format("'{}' has no {}", name_, path));
  return h5::read_all<std::int64_t>(file_, path);
}

std::vector<double> RunFileReader::table_rows_of(const std::string& table, const std::string& column,
                                                 std::int64_t first, std::int64_t count) const {
  const std::string path = table_path(table) + "/" + column;
  if (!h5::exists(file_, path)) throw IoError(fmt::format("'{}' has no {}", name_, path));
  return h5::read_rows<double>(h5::open_dataset(file_, path), static_cast<hsize_t>(first), static_cast<hsize_t>(count));
}

}  // namespace granflow::io
