// H5MD 1.1 run files; see run_file.hpp for the layout.
#include "io/run_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "io/checkpoint.hpp"

namespace granflow {
namespace {

constexpr const char* kFormatVersion = "1";
constexpr std::size_t kSampleBlock = 1024;  // samples buffered before a write
constexpr hsize_t kSeriesChunk = 1024;      // rows per chunk of /granflow/series
constexpr hsize_t kFrameChunk = 64;         // rows per chunk of small per-frame data
const std::string kParticles = "/particles/all";
const std::string kSeries = "/granflow/series";
const std::string kProvenance = "/granflow/provenance";

// Provenance attributes granflow writes itself; header.provenance may not
// reuse them, so reading the header back gives exactly what was written.
constexpr std::string_view kReservedProvenance[] = {"mode", "format_version",
                                                    "hdf5_version"};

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
  std::function<std::vector<double>(const Frame&)> get;
  std::function<void(Frame&, std::vector<double>&&)> set;
};

// Lattice vectors as rows; the sheared a2 carries the Lees-Edwards offset.
std::vector<double> box_edges(int d, double box_length, double offset) {
  std::vector<double> m(static_cast<std::size_t>(d * d), 0.0);
  for (int i = 0; i < d; ++i) m[i * d + i] = box_length;
  m[1 * d + 0] = offset;
  return m;
}

FrameElement frame_scalar(const std::string& path, double Frame::*member) {
  return {path, {}, kFrameChunk,
          [member](const Frame& f) { return std::vector<double>{f.*member}; },
          [member](Frame& f, std::vector<double>&& v) { f.*member = v.at(0); }};
}

FrameElement frame_array(const std::string& path, std::vector<hsize_t> row,
                         hsize_t chunk_rows, std::vector<double> Frame::*member) {
  return {path, std::move(row), chunk_rows,
          [member](const Frame& f) { return f.*member; },
          [member](Frame& f, std::vector<double>&& v) { f.*member = std::move(v); }};
}

std::vector<FrameElement> frame_elements(int d, std::int64_t particles, double box_length) {
  const auto ud = static_cast<hsize_t>(d);
  const auto n = static_cast<hsize_t>(particles);
  std::vector<FrameElement> elements;
  elements.push_back(
      {kParticles + "/box/edges", {ud, ud}, kFrameChunk,
       [d, box_length](const Frame& f) { return box_edges(d, box_length, f.lees_edwards_offset); },
       [](Frame&, std::vector<double>&&) {}});  // the offset is read from its observable
  // One frame per chunk: frames are large and read one at a time.
  elements.push_back(frame_array(kParticles + "/position", {n, ud}, 1, &Frame::position));
  elements.push_back(frame_array(kParticles + "/velocity", {n, ud}, 1, &Frame::velocity));
  elements.push_back(frame_scalar("/observables/strain", &Frame::strain));
  elements.push_back(frame_scalar("/observables/lees_edwards_offset", &Frame::lees_edwards_offset));
  for (const auto& [name, member] : kScalarMembers) {
    elements.push_back(
        {std::string("/observables/") + name, {}, kFrameChunk,
         [m = member](const Frame& f) { return std::vector<double>{f.observables.*m}; },
         [m = member](Frame& f, std::vector<double>&& v) { f.observables.*m = v.at(0); }});
  }
  for (const auto& [name, member] : kTensorMembers) {
    elements.push_back(
        {std::string("/observables/") + name, {ud, ud}, kFrameChunk,
         [m = member](const Frame& f) { return f.observables.*m; },
         [m = member](Frame& f, std::vector<double>&& v) { f.observables.*m = std::move(v); }});
  }
  return elements;
}

// One double-valued column of /granflow/series (step is int64, handled apart).
struct SeriesField {
  std::string name;
  std::size_t width;  // values per sample
  std::function<void(const Sample&, std::vector<double>&)> put;  // appends
  std::function<void(Sample&, const double*)> take;
};

std::vector<SeriesField> series_fields(int d) {
  std::vector<SeriesField> fields;
  fields.push_back({"time", 1, [](const Sample& s, std::vector<double>& out) { out.push_back(s.time); },
                    [](Sample& s, const double* v) { s.time = *v; }});
  fields.push_back({"strain", 1, [](const Sample& s, std::vector<double>& out) { out.push_back(s.strain); },
                    [](Sample& s, const double* v) { s.strain = *v; }});
  for (const auto& [name, member] : kScalarMembers) {
    fields.push_back(
        {name, 1,
         [m = member](const Sample& s, std::vector<double>& out) { out.push_back(s.observables.*m); },
         [m = member](Sample& s, const double* v) { s.observables.*m = *v; }});
  }
  const auto dd = static_cast<std::size_t>(d * d);
  fields.push_back(
      {"pressure_tensor", dd,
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
  if (h.dimension != 2 && h.dimension != 3)
    refuse(fmt::format("dimension is {}, must be 2 or 3", h.dimension));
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
  h5::write_attribute(creator, "version",
                      provenance_value(header, "code_version").value_or("unknown"));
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

void create_frame_element(hid_t file, const FrameElement& element) {
  const h5::Group group = h5::create_group(file, element.path);
  h5::create_extendible<double>(group, "value", element.row, element.chunk_rows);
  h5::create_extendible<std::int64_t>(group, "step", {}, kFrameChunk);
  h5::create_extendible<double>(group, "time", {}, kFrameChunk);
}

void describe(hid_t file, const std::string& path, const std::string& text) {
  h5::write_attribute(h5::open_group(file, path), "description", text);
}

void create_series(hid_t file, int d) {
  const h5::Group series = h5::create_group(file, kSeries);
  h5::create_extendible<std::int64_t>(series, "step", {}, kSeriesChunk);
  for (const SeriesField& field : series_fields(d))
    h5::create_extendible<double>(series, field.name, series_row(field, d), kSeriesChunk);
}

void write_provenance(hid_t file, const RunHeader& header) {
  const h5::Group group = h5::create_group(file, kProvenance, /*track_attribute_order=*/true);
  h5::write_string_dataset(group, "config", header.config_toml);
  h5::write_attribute(group, "mode", header.mode);
  h5::write_attribute(group, "format_version", std::string(kFormatVersion));
  h5::write_attribute(group, "hdf5_version", h5::library_version());
  for (const auto& [name, value] : header.provenance) h5::write_attribute(group, name, value);
  h5::write_attribute(h5::open_group(file, "/granflow"), "box_length", header.box_length);
}

void write_layout(hid_t file, const RunHeader& header) {
  write_h5md_metadata(file, header);
  write_particle_constants(file, header);
  const auto n = static_cast<std::int64_t>(header.species.size());
  for (const FrameElement& element : frame_elements(header.dimension, n, header.box_length))
    create_frame_element(file, element);
  describe(file, kParticles + "/position", "positions wrapped into the Lees-Edwards box");
  describe(file, kParticles + "/velocity",
           "nonaffine velocity: particle velocity minus the affine shear flow (rate * y along x)");
  describe(file, kParticles + "/box/edges",
           "rows are the lattice vectors; a2 = (lees_edwards_offset, L[, 0])");
  create_series(file, header.dimension);
  write_provenance(file, header);
}

// ---- opening -------------------------------------------------------------

// Refuses files that lack the run layout, naming the first missing object.
void require_run_layout(hid_t file, const std::string& name) {
  const std::string position = kParticles + "/position";
  if (h5::exists(file, kCheckpointGroup) && !h5::exists(file, position))
    throw IoError(fmt::format("'{}' is a granflow checkpoint, not a run file", name));
  const std::string required[] = {"/h5md", kParticles + "/box", position,
                                  kParticles + "/species", kProvenance, kSeries + "/step"};
  for (const std::string& path : required)
    if (!h5::exists(file, path))
      throw IoError(fmt::format("'{}' has no {}: not a granflow run file", name, path));
}

struct RunShape {
  int dimension;
  std::int64_t particles;
  double box_length;
};

RunShape read_shape(hid_t file, const std::string& name) {
  RunShape s{};
  s.dimension = h5::read_attribute<int>(h5::open_group(file, kParticles + "/box"), "dimension");
  if (s.dimension != 2 && s.dimension != 3)
    throw IoError(fmt::format("'{}': box dimension is {}, must be 2 or 3", name, s.dimension));
  s.particles = static_cast<std::int64_t>(
      h5::shape(h5::open_dataset(file, kParticles + "/species")).at(0));
  s.box_length = h5::read_attribute<double>(h5::open_group(file, "/granflow"), "box_length");
  return s;
}

hsize_t rows(hid_t file, const std::string& path) {
  return h5::shape(h5::open_dataset(file, path)).at(0);
}

// Frames fully present: the shortest of every element's value/step/time.
std::int64_t complete_frames(hid_t file, const std::vector<FrameElement>& elements) {
  hsize_t count = rows(file, elements.front().path + "/value");
  for (const FrameElement& e : elements)
    for (const char* part : {"/value", "/step", "/time"}) count = std::min(count, rows(file, e.path + part));
  return static_cast<std::int64_t>(count);
}

std::int64_t complete_samples(hid_t file, int d) {
  hsize_t count = rows(file, kSeries + "/step");
  for (const SeriesField& field : series_fields(d))
    count = std::min(count, rows(file, kSeries + "/" + field.name));
  return static_cast<std::int64_t>(count);
}

void check_keep(const std::string& name, const char* what, std::int64_t keep, std::int64_t have) {
  if (keep < 0 || keep > have)
    throw IoError(fmt::format("cannot resume '{}': it has {} {}, cannot keep {} "
                              "(is the checkpoint from this run?)",
                              name, have, what, keep));
}

void truncate_frames(hid_t file, const std::vector<FrameElement>& elements, std::int64_t keep) {
  for (const FrameElement& e : elements)
    for (const char* part : {"/value", "/step", "/time"})
      h5::resize_rows(h5::open_dataset(file, e.path + part), static_cast<hsize_t>(keep));
}

void truncate_series(hid_t file, int d, std::int64_t keep) {
  h5::resize_rows(h5::open_dataset(file, kSeries + "/step"), static_cast<hsize_t>(keep));
  for (const SeriesField& field : series_fields(d))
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

template <h5::Number T>
void put_rows(hid_t file, const std::string& path, hsize_t first, const std::vector<T>& data,
              hsize_t count) {
  const h5::Dataset dset = h5::open_dataset(file, path);
  h5::resize_rows(dset, first + count);
  h5::write_rows(dset, first, data.data(), count);
}

}  // namespace

// ---- RunFileWriter -------------------------------------------------------

RunFileWriter::RunFileWriter(h5::File file, std::string name, int dimension,
                             std::int64_t particles, double box_length, std::int64_t frames,
                             std::int64_t samples)
    : file_(std::move(file)),
      name_(std::move(name)),
      dimension_(dimension),
      particles_(particles),
      box_length_(box_length),
      frames_(frames),
      samples_on_disk_(samples) {
  pending_.reserve(kSampleBlock);
}

RunFileWriter RunFileWriter::create(const std::filesystem::path& path, const RunHeader& header,
                                    bool overwrite) {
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
  return RunFileWriter(std::move(file), name, header.dimension,
                       static_cast<std::int64_t>(header.species.size()), header.box_length, 0, 0);
}

RunFileWriter RunFileWriter::reopen(const std::filesystem::path& path, std::int64_t frames_keep,
                                    std::int64_t samples_keep) {
  const std::string name = path.string();
  h5::File file = h5::open_file(path, /*writable=*/true);
  require_run_layout(file, name);
  const RunShape s = read_shape(file, name);
  const auto elements = frame_elements(s.dimension, s.particles, s.box_length);
  check_keep(name, "frames", frames_keep, complete_frames(file, elements));
  check_keep(name, "samples", samples_keep, complete_samples(file, s.dimension));
  truncate_frames(file, elements, frames_keep);
  truncate_series(file, s.dimension, samples_keep);
  h5::check(H5Fflush(file, H5F_SCOPE_GLOBAL), file, "cannot flush");
  return RunFileWriter(std::move(file), name, s.dimension, s.particles, s.box_length,
                       frames_keep, samples_keep);
}

RunFileWriter& RunFileWriter::operator=(RunFileWriter&& other) noexcept {
  if (this != &other) {
    close_quietly();
    file_ = std::move(other.file_);
    name_ = std::move(other.name_);
    dimension_ = other.dimension_;
    particles_ = other.particles_;
    box_length_ = other.box_length_;
    frames_ = other.frames_;
    samples_on_disk_ = other.samples_on_disk_;
    pending_ = std::move(other.pending_);
  }
  return *this;
}

RunFileWriter::~RunFileWriter() { close_quietly(); }

void RunFileWriter::close_quietly() noexcept {
  if (!file_) return;
  try {
    flush();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granflow: warning: %s\n", e.what());
  } catch (...) {
  }
  if (!file_.close())
    std::fprintf(stderr, "granflow: warning: closing '%s' failed\n", name_.c_str());
}

void RunFileWriter::write_frame(const Frame& frame) {
  if (!file_) throw IoError("write_frame on a closed run file writer");
  const auto elements = frame_elements(dimension_, particles_, box_length_);
  // Check every entry before writing any, so a bad frame leaves the file as it was.
  std::vector<std::vector<double>> values;
  for (const FrameElement& e : elements) {
    values.push_back(e.get(frame));
    const hsize_t expected = h5::element_count(e.row);
    if (values.back().size() != expected)
      throw IoError(fmt::format("'{}': frame at step {}: {} needs {} values, got {}", name_,
                                frame.step, e.path, expected, values.back().size()));
  }
  const auto index = static_cast<hsize_t>(frames_);
  for (std::size_t i = 0; i < elements.size(); ++i) {
    put_row(file_, elements[i].path + "/value", index, values[i].data());
    put_row(file_, elements[i].path + "/step", index, &frame.step);
    put_row(file_, elements[i].path + "/time", index, &frame.time);
  }
  ++frames_;
}

void RunFileWriter::append_sample(const Sample& sample) {
  if (!file_) throw IoError("append_sample on a closed run file writer");
  const auto dd = static_cast<std::size_t>(dimension_ * dimension_);
  if (sample.observables.pressure_tensor.size() != dd)
    throw IoError(fmt::format("'{}': sample at step {}: pressure_tensor needs {} values, got {}",
                              name_, sample.step, dd, sample.observables.pressure_tensor.size()));
  pending_.push_back(sample);
  if (pending_.size() >= kSampleBlock) write_pending_samples();
}

void RunFileWriter::write_pending_samples() {
  if (pending_.empty()) return;
  const auto first = static_cast<hsize_t>(samples_on_disk_);
  const hsize_t count = pending_.size();
  std::vector<std::int64_t> steps;
  for (const Sample& s : pending_) steps.push_back(s.step);
  put_rows(file_, kSeries + "/step", first, steps, count);
  for (const SeriesField& field : series_fields(dimension_)) {
    std::vector<double> column;
    column.reserve(count * field.width);
    for (const Sample& s : pending_) field.put(s, column);
    put_rows(file_, kSeries + "/" + field.name, first, column, count);
  }
  samples_on_disk_ += static_cast<std::int64_t>(count);
  pending_.clear();
}

void RunFileWriter::flush() {
  if (!file_) return;
  write_pending_samples();
  h5::check(H5Fflush(file_, H5F_SCOPE_GLOBAL), file_, "cannot flush");
}

// ---- RunFileReader -------------------------------------------------------

RunFileReader::RunFileReader(const std::filesystem::path& path)
    : file_(h5::open_file(path, /*writable=*/false)), name_(path.string()) {
  require_run_layout(file_, name_);
  const RunShape s = read_shape(file_, name_);
  dimension_ = s.dimension;
  particles_ = s.particles;
  box_length_ = s.box_length;
}

RunHeader RunFileReader::header() const {
  RunHeader h;
  h.dimension = dimension_;
  h.box_length = box_length_;
  h.species = h5::read_all<int>(file_, kParticles + "/species");
  h.radius = h5::read_all<double>(file_, kParticles + "/radius");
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

std::int64_t RunFileReader::frame_count() const {
  return static_cast<std::int64_t>(rows(file_, kParticles + "/position/value"));
}

Frame RunFileReader::frame(std::int64_t index) const {
  const std::int64_t count = frame_count();
  const std::int64_t at = index < 0 ? index + count : index;
  if (count == 0) throw IoError(fmt::format("'{}' has no frames", name_));
  if (at < 0 || at >= count)
    throw IoError(fmt::format("'{}': frame {} out of range; valid are 0..{} or -{}..-1", name_,
                              index, count - 1, count));
  const auto row = static_cast<hsize_t>(at);
  Frame frame;
  for (FrameElement& e : frame_elements(dimension_, particles_, box_length_)) {
    std::vector<double> values = h5::read_rows<double>(h5::open_dataset(file_, e.path + "/value"), row, 1);
    if (values.size() != h5::element_count(e.row))
      throw IoError(fmt::format("'{}': {}/value has {} values per frame, expected {}", name_,
                                e.path, values.size(), h5::element_count(e.row)));
    e.set(frame, std::move(values));
  }
  const std::string position = kParticles + "/position";
  frame.step = h5::read_rows<std::int64_t>(h5::open_dataset(file_, position + "/step"), row, 1).at(0);
  frame.time = h5::read_rows<double>(h5::open_dataset(file_, position + "/time"), row, 1).at(0);
  return frame;
}

std::vector<Sample> RunFileReader::samples() const {
  const auto steps = h5::read_all<std::int64_t>(file_, kSeries + "/step");
  std::vector<Sample> samples(steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) samples[i].step = steps[i];
  for (const SeriesField& field : series_fields(dimension_)) {
    const std::string path = kSeries + "/" + field.name;
    const auto values = h5::read_all<double>(file_, path);
    if (values.size() != samples.size() * field.width)
      throw IoError(fmt::format("'{}': {} has {} values, expected {} ({} samples)", name_, path,
                                values.size(), samples.size() * field.width, samples.size()));
    for (std::size_t i = 0; i < samples.size(); ++i) field.take(samples[i], &values[i * field.width]);
  }
  return samples;
}

}  // namespace granflow
