#include "analysis/run_input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/run_file.hpp"

namespace granflow::analysis {

namespace {
const std::string kParticles = "/particles/all";
}

std::string pick_field_path(hid_t file, const std::string& name) {
  for (const char* element : {"/velocity", "/displacement"}) {
    const std::string path = kParticles + element + "/value";
    if (io::h5::exists(file, path)) return path;
  }
  throw io::IoError(fmt::format("'{}' has neither {}/velocity nor {}/displacement: no field to analyse", name,
                                kParticles, kParticles));
}

RunInput open_run_input(const std::filesystem::path& path, double from_strain, double to_strain) {
  RunInput in;
  in.path = path;
  const std::string name = path.string();
  if (io::is_checkpoint_file(path))
    throw io::IoError(fmt::format("'{}' is a granflow checkpoint, not a run file", name));
  const io::RunFileReader reader(path);  // validates the layout
  const io::RunHeader header = reader.header();
  in.mode = header.mode;
  in.dimension = header.dimension;
  in.box_length = header.box_length;
  in.particles = static_cast<std::int64_t>(header.species.size());
  if (header.radius.size() != header.species.size())
    throw io::IoError(fmt::format("'{}': {}/radius and {}/species differ in length", name, kParticles, kParticles));
  const auto [small, large] = std::minmax_element(header.radius.begin(), header.radius.end());
  if (!(std::isfinite(in.box_length) && in.box_length > 0))
    throw io::IoError(fmt::format("'{}': /granflow@box_length {} is not a positive length", name, in.box_length));
  if (header.radius.empty() || !(*small > 0) || !(*large < in.box_length / 2))
    throw io::IoError(
        fmt::format("'{}': {}/radius must hold positive radii below half the box length {:g} (found {:g} to "
                    "{:g})",
                    name, kParticles, in.box_length, *small, *large));
  in.mean_diameter = *small + *large;
  const io::h5::File file = io::h5::open_file(path, false);
  in.field_path = pick_field_path(file, name);
  // The route decides how the field is read (velocity or displacement): the
  // provenance must agree with what the frames hold.
  const bool displacement = in.field_path.find("/displacement") != std::string::npos;
  if ((in.mode == "md" && displacement) || (in.mode == "aqs" && !displacement))
    throw io::IoError(
        fmt::format("'{}': its provenance says mode '{}' but its frames hold {}; the file is inconsistent", name,
                    in.mode, in.field_path));
  const std::int64_t count = reader.frame_count();
  const auto strain = io::h5::read_all<double>(file, "/observables/strain/value");
  const auto field_rows = static_cast<std::int64_t>(io::h5::rows(io::h5::open_dataset(file, in.field_path)));
  const std::int64_t usable = std::min({count, static_cast<std::int64_t>(strain.size()), field_rows});
  for (std::int64_t f = 0; f < usable; ++f)
    if (strain[f] >= from_strain && strain[f] <= to_strain) {
      in.frames.push_back(f);
      in.strains.push_back(strain[f]);
    }
  if (in.frames.empty())
    throw io::IoError(fmt::format("'{}': no frame with strain in [{:g}, {:g}] ({} frames in the file)", name,
                                  from_strain, to_strain, usable));
  return in;
}

template <int D>
Snapshot<D> read_snapshot(const RunInput& input, std::size_t which) {
  const std::string name = input.path.string();
  const io::h5::File file = io::h5::open_file(input.path, false);
  const auto row = static_cast<hsize_t>(input.frames.at(which));
  const auto n = static_cast<std::size_t>(input.particles);
  const auto read_row = [&](const std::string& path, std::size_t expect) {
    std::vector<double> v = io::h5::read_rows<double>(io::h5::open_dataset(file, path), row, 1);
    if (v.size() != expect)
      throw io::IoError(fmt::format("'{}': {} has {} values per frame, expected {}", name, path, v.size(), expect));
    return v;
  };
  const auto pos = read_row(kParticles + "/position/value", n * D);
  const auto field = read_row(input.field_path, n * D);
  Snapshot<D> s;
  s.box.L = input.box_length;
  s.box.offset = read_row("/observables/lees_edwards_offset/value", 1)[0];
  s.strain = read_row("/observables/strain/value", 1)[0];
  s.step = io::h5::read_rows<std::int64_t>(io::h5::open_dataset(file, kParticles + "/position/step"), row, 1).at(0);
  s.radius = io::h5::read_all<double>(file, kParticles + "/radius");
  s.position.resize(n);
  s.field.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < D; ++a) {
      s.position[i][a] = pos[i * D + a];
      s.field[i][a] = field[i * D + a];
    }
  // What the kernels assume, checked here: a finite offset and field (the
  // NUFFT's spreading indexes by them) and positions inside the cell.
  if (!std::isfinite(s.box.offset))
    throw io::IoError(
        fmt::format("'{}': frame {} has a non-finite /observables/lees_edwards_offset ({})", name, row, s.box.offset));
  for (const auto& u : s.field)
    for (int a = 0; a < D; ++a)
      if (!std::isfinite(u[a]))
        throw io::IoError(fmt::format("'{}': frame {} has a non-finite {}", name, row, input.field_path));
  // Positions are stored wrapped; wrap again so round-off at a face cannot
  // put one outside [0, 1) in fractional coordinates.
  for (auto& r : s.position) {
    for (int a = 0; a < D; ++a)
      if (!std::isfinite(r[a])) throw io::IoError(fmt::format("'{}': frame {} has a non-finite position", name, row));
    r = s.box.wrap(r);
  }
  return s;
}

template Snapshot<2> read_snapshot<2>(const RunInput&, std::size_t);
template Snapshot<3> read_snapshot<3>(const RunInput&, std::size_t);

}  // namespace granflow::analysis
