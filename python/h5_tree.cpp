#include "h5_tree.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include "arrays.hpp"
#include "io/io_error.hpp"

namespace granflow::python {

namespace py = pybind11;

namespace {

std::vector<std::string> member_names(hid_t group) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  // Creation order where the file tracks it (the writers' order), else by name.
  if (H5Literate(group, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, collect, &names) < 0) {
    names.clear();
    io::h5::check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names), group,
                  fmt::format("cannot list the members of {}", io::h5::object_name(group)));
  }
  return names;
}

template <class T>
py::array_t<T> read_numbers(hid_t object, hid_t space, bool attribute) {
  const std::vector<hsize_t> dims = io::h5::extent(space);
  std::vector<py::ssize_t> shape(dims.begin(), dims.end());
  py::array_t<T> out(shape);
  if (out.size() == 0) return out;
  const herr_t status =
      attribute ? H5Aread(object, io::h5::memory_type<T>(), out.mutable_data())
                : H5Dread(object, io::h5::memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.mutable_data());
  io::h5::check(status, object, fmt::format("cannot read {}", io::h5::object_name(object)));
  return out;
}

// A number array as a Python number when it holds one value and no axis.
py::object scalar_or_array(py::array a) {
  if (a.ndim() == 0) return a.attr("item")();
  return a;
}

py::object attribute_value(hid_t loc, const std::string& name) {
  const io::h5::Attribute attr(H5Aopen(loc, name.c_str(), H5P_DEFAULT));
  if (!attr) io::h5::fail(loc, fmt::format("cannot open attribute '{}' of {}", name, io::h5::object_name(loc)));
  const io::h5::Datatype type(H5Aget_type(attr));
  const io::h5::Dataspace space(H5Aget_space(attr));
  switch (H5Tget_class(type)) {
    case H5T_FLOAT:
      return scalar_or_array(read_numbers<double>(attr, space, true));
    case H5T_INTEGER:
      return scalar_or_array(read_numbers<std::int64_t>(attr, space, true));
    case H5T_STRING:
      if (H5Sget_simple_extent_ndims(space) == 0) return py::str(io::h5::read_attribute<std::string>(loc, name));
      return py::cast(io::h5::read_string_array_attribute(loc, name));
    default:
      return py::str("(unreadable type)");
  }
}

}  // namespace

py::dict attributes(hid_t file, const std::string& path) {
  py::dict out;
  const io::h5::Handle<&H5Oclose> object(H5Oopen(file, path.c_str(), H5P_DEFAULT));
  if (!object) io::h5::fail(file, fmt::format("cannot open {}", path));
  for (const std::string& name : io::h5::attribute_names(object)) out[py::str(name)] = attribute_value(object, name);
  return out;
}

py::object dataset_value(hid_t file, const std::string& path) {
  const io::h5::Dataset dset = io::h5::open_dataset(file, path);
  const io::h5::Datatype type(H5Dget_type(dset));
  const io::h5::Dataspace space(H5Dget_space(dset));
  switch (H5Tget_class(type)) {
    case H5T_FLOAT:
      return read_numbers<double>(dset, space, false);
    case H5T_INTEGER:
      return read_numbers<std::int64_t>(dset, space, false);
    case H5T_STRING:
      return py::str(io::h5::read_string_dataset(file, path));
    default:
      return py::str("(unreadable type)");
  }
}

py::dict group_tree(hid_t file, const std::string& path) {
  py::dict out;
  const io::h5::Group group = io::h5::open_group(file, path);
  for (const std::string& name : member_names(group)) {
    const std::string child = path == "/" ? "/" + name : path + "/" + name;
    const io::h5::Handle<&H5Oclose> object(H5Oopen(file, child.c_str(), H5P_DEFAULT));
    if (!object) io::h5::fail(file, fmt::format("cannot open {}", child));
    const H5I_type_t kind = H5Iget_type(object);
    if (kind == H5I_GROUP)
      out[py::str(name)] = group_tree(file, child);
    else if (kind == H5I_DATASET)
      out[py::str(name)] = dataset_value(file, child);
  }
  py::dict attrs = attributes(file, path);
  if (py::len(attrs) > 0) out["attrs"] = attrs;
  return out;
}

}  // namespace granflow::python
