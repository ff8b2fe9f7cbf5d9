// numpy arrays in and out: the frames an analysis takes (positions,
// nonaffine velocities, radii, box and Lees-Edwards offset), checked and
// refused by argument name, and std::vectors handed back as numpy arrays.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/snapshot.hpp"

namespace granflow::python {

namespace py = pybind11;

// What the frame arguments hold, before any copy into snapshots.
struct FrameShape {
  int dimension = 3;
  std::size_t frames = 1, particles = 0;
  bool single = true;  // positions were (N, d): results carry no frame axis
};

// One or more frames of one box, checked: positions and velocities (N, d)
// or (F, N, d), float64; radii (N,); box a side length, d equal lengths,
// the (d, d) edge matrix (rows the lattice vectors, a2 = (delta, L[, 0]))
// or one per frame (F, d, d); offset None, a number or (F,).
struct FrameArguments {
  py::object positions, velocities, radii, box, offset;
};

FrameShape frame_shape(const FrameArguments& a);

// The frames as snapshots (positions wrapped into the cell, as the run-file
// reader does). Throws ValueError naming the argument for a value that is
// not finite, radii that are not positive or not below L / 2.
template <int D>
std::vector<analysis::Snapshot<D>> snapshots(const FrameArguments& a, const FrameShape& shape);

// The radii's d_m = R_S + R_L, the unit the analyses' defaults follow.
double mean_diameter(const std::vector<double>& radius);

// A float64 array of `name`, C-contiguous, refused (TypeError) when its
// dtype is not a floating one of 8 bytes, (ValueError) when its number of
// axes is not `ndim` (any when ndim < 0).
py::array_t<double, py::array::c_style> float64_array(const py::object& value, const std::string& name, int ndim = -1);

// Copies into a new numpy array of that shape.
template <class T>
py::array_t<T> to_numpy(const std::vector<T>& values, std::vector<py::ssize_t> shape = {});

// Raises ValueError with the message.
[[noreturn]] void refuse(const std::string& message);

}  // namespace granflow::python
