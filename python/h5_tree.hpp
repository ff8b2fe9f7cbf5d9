// An HDF5 group as nested dicts: subgroups as dicts, numeric datasets as
// numpy arrays (float64 or int64, their shape kept), string datasets as
// str, and each group's attributes under the key "attrs". The analysis and
// fssa files are laid out for this (one group per result, attributes for
// the fitted numbers), so their readers need no list of names.
#pragma once
#include <pybind11/pybind11.h>

#include <string>

#include "io/h5.hpp"

namespace granflow::python {

// The tree under `path` of an open file. Throws IoError naming the file and
// the object when something cannot be read.
pybind11::dict group_tree(hid_t file, const std::string& path);

// The attributes of the object at `path`, as Python numbers, str, lists of
// str or numpy arrays.
pybind11::dict attributes(hid_t file, const std::string& path);

// One dataset: a numpy array, or a str for a string dataset.
pybind11::object dataset_value(hid_t file, const std::string& path);

}  // namespace granflow::python
