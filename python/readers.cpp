// read_run, read_analysis, read_fssa: granflow's files as dicts of numpy
// arrays. A run file goes through the run-file reader (src/io), which
// validates it and refuses a damaged one with the CLI's message; analysis
// and fssa files are checked for their kind and format version, then read
// as trees (h5_tree.hpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include <filesystem>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "h5_tree.hpp"
#include "io/format_version.hpp"
#include "io/io_error.hpp"
#include "io/run_file.hpp"

namespace granflow::python {

namespace {

using namespace pybind11::literals;
namespace fs = std::filesystem;

void require_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw io::IoError(fmt::format("cannot open '{}': no such file", path.string()));
}

// The frame indices asked for (negative count from the end), checked.
std::vector<std::int64_t> frame_indices(const std::optional<std::vector<std::int64_t>>& asked, std::int64_t count,
                                        const std::string& name) {
  std::vector<std::int64_t> out;
  if (!asked) {
    for (std::int64_t f = 0; f < count; ++f) out.push_back(f);
    return out;
  }
  for (std::int64_t f : *asked) {
    const std::int64_t i = f < 0 ? count + f : f;
    if (i < 0 || i >= count) throw io::IoError(fmt::format("'{}' has {} frames; there is no frame {}", name, count, f));
    out.push_back(i);
  }
  return out;
}

py::dict frames_of(const io::RunFileReader& reader, const io::RunHeader& header, const std::vector<std::int64_t>& which,
                   hid_t file) {
  const auto n = py::ssize_t(header.radius.size()), d = py::ssize_t(header.dimension);
  const auto frames = py::ssize_t(which.size());
  std::vector<std::int64_t> step;
  std::vector<double> time, strain, offset, position, field, edges;
  const bool displacement = header.contents.displacement;
  const std::vector<double> all_edges = io::h5::read_all<double>(file, "/particles/all/box/edges/value");
  for (std::int64_t f : which) {
    const io::Frame frame = reader.frame(f);
    step.push_back(frame.step);
    time.push_back(header.contents.time ? frame.time : std::nan(""));
    strain.push_back(frame.strain);
    offset.push_back(frame.lees_edwards_offset);
    position.insert(position.end(), frame.position.begin(), frame.position.end());
    const auto& u = displacement ? frame.displacement : frame.velocity;
    field.insert(field.end(), u.begin(), u.end());
    const auto first = all_edges.begin() + f * d * d;
    if (std::size_t((f + 1) * d * d) <= all_edges.size()) edges.insert(edges.end(), first, first + d * d);
  }
  if (edges.size() != std::size_t(frames * d * d))
    throw io::IoError(
        fmt::format("'{}': /particles/all/box/edges/value holds {} values, fewer than {} frames of {} x {}",
                    io::h5::file_name(file), all_edges.size(), reader.frame_count(), d, d));
  py::dict out("step"_a = to_numpy(step), "time"_a = to_numpy(time), "strain"_a = to_numpy(strain),
               "lees_edwards_offset"_a = to_numpy(offset), "position"_a = to_numpy(position, {frames, n, d}),
               "box_edges"_a = to_numpy(edges, {frames, d, d}));
  out[displacement ? "displacement" : "velocity"] = to_numpy(field, {frames, n, d});
  return out;
}

// /observables/<name>/value of the frames read.
py::dict observables_of(hid_t file, const std::vector<std::int64_t>& which) {
  py::dict out;
  if (!io::h5::exists(file, "/observables")) return out;
  py::dict tree = group_tree(file, "/observables");
  const auto index = to_numpy(which);
  for (auto [name, group] : tree) {
    if (!py::isinstance<py::dict>(group) || !group.cast<py::dict>().contains("value")) continue;
    out[name] = group.cast<py::dict>()["value"].attr("__getitem__")(index);
  }
  return out;
}

py::dict read_run(const fs::path& path, const std::optional<std::vector<std::int64_t>>& frames) {
  const std::string name = path.string();
  require_file(path);
  if (io::is_checkpoint_file(path))
    throw io::IoError(fmt::format("'{}' is a granflow checkpoint, not a run file", name));
  const io::RunFileReader reader(path);  // validates the layout
  const io::RunHeader header = reader.header();
  const io::h5::File file = io::h5::open_file(path, false);
  const std::vector<std::int64_t> which = frame_indices(frames, reader.frame_count(), name);
  py::dict frame_dict = frames_of(reader, header, which, file);
  frame_dict["index"] = to_numpy(which);
  frame_dict["observables"] = observables_of(file, which);
  py::dict provenance = group_tree(file, "/granflow/provenance");
  py::dict tables;  // a driver's own tables (aqs: steps, events)
  for (auto [table, value] : group_tree(file, "/granflow")) {
    const std::string t = py::str(table);
    if (t != "series" && t != "provenance" && t != "attrs" && py::isinstance<py::dict>(value)) tables[table] = value;
  }
  return py::dict(
      "path"_a = name, "mode"_a = header.mode, "dimension"_a = header.dimension, "box_length"_a = header.box_length,
      "particles"_a = header.radius.size(), "species"_a = py::array(py::cast(header.species)),
      "radius"_a = to_numpy(header.radius), "config"_a = header.config_toml,
      "attributes"_a = attributes(file, "/granflow"), "provenance"_a = provenance, "frames"_a = frame_dict,
      "series"_a = io::h5::exists(file, "/granflow/series") ? group_tree(file, "/granflow/series") : py::dict(),
      "tables"_a = tables);
}

// The stored options JSON as a dict.
py::object parsed_json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::dict read_analysis(const fs::path& path) {
  const std::string name = path.string();
  require_file(path);
  const io::h5::File file = io::h5::open_file(path, false);
  io::check_format_version(file, name, "analysis file");
  const std::string mode =
      io::h5::exists(file, "/granflow/provenance")
          ? io::h5::read_attribute<std::string>(io::h5::open_group(file, "/granflow/provenance"), "mode")
          : std::string("none");
  if (mode != "analyze" || !io::h5::exists(file, "/analysis"))
    throw io::IoError(
        fmt::format("'{}' is not a granflow analysis file (its provenance mode is '{}'; granflow analyze "
                    "writes 'analyze' and /analysis)",
                    name, mode));
  py::dict out = group_tree(file, "/analysis");
  out["path"] = name;
  out["provenance"] = group_tree(file, "/granflow/provenance");
  if (io::h5::exists(file, "/granflow/provenance/options"))
    out["options"] = parsed_json(io::h5::read_string_dataset(file, "/granflow/provenance/options"));
  return out;
}

py::dict read_fssa(const fs::path& path) {
  const std::string name = path.string();
  require_file(path);
  const io::h5::File file = io::h5::open_file(path, false);
  if (!io::h5::exists(file, "/fssa") || !io::h5::has_attribute(io::h5::open_group(file, "/fssa"), "format_version"))
    throw io::IoError(fmt::format("'{}' has no /fssa format_version: not a granflow fssa file", name));
  const auto version = io::h5::read_attribute<std::string>(io::h5::open_group(file, "/fssa"), "format_version");
  if (version.substr(0, version.find('.')) != std::to_string(io::kFormatMajor))
    throw io::IoError(fmt::format("'{}': fssa file format version {}; this granflow reads format {}.x: rerun fssa",
                                  name, version, io::kFormatMajor));
  py::dict out = group_tree(file, "/fssa");
  out["path"] = name;
  return out;
}

}  // namespace

void bind_readers(py::module_& m) {
  m.def("read_run", &read_run, py::arg("path"), py::arg("frames") = py::none(),
        "A granflow run file (md, aqs or imported) as a dict: mode, dimension, box_length, species, radius,\n"
        "config (the stored TOML), attributes, provenance; frames: index, step, time, strain,\n"
        "lees_edwards_offset, position (F, N, d), velocity (md) or displacement (aqs), box_edges (F, d, d),\n"
        "observables; series: /granflow/series; tables: the driver's own tables (aqs steps, events).\n"
        "frames: a list of frame indices to read (negative from the end); default all.");
  m.def("read_analysis", &read_analysis, py::arg("path"),
        "A granflow analyze output as nested dicts: one per group of /analysis (spectrum, correlation, pdf,\n"
        "vorticity, clusters[, fields]) with datasets as arrays and attributes under 'attrs'; options: the\n"
        "options used; provenance.");
  m.def("read_fssa", &read_fssa, py::arg("path"),
        "A granflow fssa output as nested dicts of /fssa: per route its fit attributes, runs, sizes L_k\n"
        "(catalogue, CCDFs, densities, collapsed curves), bootstrap and threshold scan.");
}

}  // namespace granflow::python
