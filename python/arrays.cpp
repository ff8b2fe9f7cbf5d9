#include "arrays.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace granflow::python {

namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += fmt::format("{}{}", i ? ", " : "", a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

bool is_number(const py::object& v) {
  return py::isinstance<py::float_>(v) || (py::isinstance<py::int_>(v) && !py::isinstance<py::bool_>(v));
}

// The side length and the offset of every frame, from `box` and `offset`.
struct BoxValues {
  double L = 0;
  std::vector<double> offset;  // [frames]
};

// Checks one (d, d) edge matrix is the Lees-Edwards cell and returns (L, delta).
std::pair<double, double> from_edges(const double* e, int d, const std::string& where) {
  const double L = e[0];
  const double tol = 1e-12 * std::abs(L);
  bool ok = std::isfinite(L) && L > 0 && std::isfinite(e[d]);
  for (int r = 0; r < d; ++r)
    for (int c = 0; c < d; ++c) {
      if (r == 1 && c == 0) continue;  // the offset
      const double want = r == c ? L : 0.0;
      ok = ok && std::abs(e[r * d + c] - want) <= tol;
    }
  if (!ok)
    refuse(
        fmt::format("{}: the edges must be the sheared cubic cell, rows a1 = (L, 0{}), a2 = (delta, L{}){} with "
                    "L > 0",
                    where, d == 3 ? ", 0" : "", d == 3 ? ", 0" : "", d == 3 ? ", a3 = (0, 0, L)" : ""));
  return {L, e[d]};
}

BoxValues box_values(const FrameArguments& a, const FrameShape& s) {
  BoxValues b;
  std::optional<std::vector<double>> edge_offsets;
  const int d = s.dimension;
  if (is_number(a.box)) {
    b.L = a.box.cast<double>();
  } else {
    const auto box = float64_array(a.box, "box");
    const double* v = box.data();
    if (box.ndim() == 0) {
      b.L = v[0];
    } else if (box.ndim() == 1 && box.shape(0) == d) {
      b.L = v[0];
      for (int i = 1; i < d; ++i)
        if (v[i] != v[0])
          refuse(
              fmt::format("box: granflow's cell is cubic, but the lengths given differ ({:g} and {:g})", v[0], v[i]));
    } else if (box.ndim() == 2 && box.shape(0) == d && box.shape(1) == d) {
      const auto [L, delta] = from_edges(v, d, "box");
      b.L = L;
      edge_offsets = std::vector<double>(s.frames, delta);
    } else if (box.ndim() == 3 && std::size_t(box.shape(0)) == s.frames && box.shape(1) == d && box.shape(2) == d) {
      edge_offsets.emplace();
      for (std::size_t f = 0; f < s.frames; ++f) {
        const auto [L, delta] = from_edges(v + f * d * d, d, fmt::format("box[{}]", f));
        if (f > 0 && L != b.L)
          refuse(fmt::format("box: frame {} has L = {:g} but frame 0 has {:g}; the frames of one call share the box", f,
                             L, b.L));
        b.L = L;
        edge_offsets->push_back(delta);
      }
    } else {
      refuse(
          fmt::format("box must be a side length, {0} equal lengths, the ({0}, {0}) edge matrix or one per frame "
                      "({1}, {0}, {0}); got shape {2}",
                      d, s.frames, shape_text(box)));
    }
  }
  if (!(std::isfinite(b.L) && b.L > 0)) refuse(fmt::format("box: the side length must be positive, got {:g}", b.L));
  if (a.offset.is_none()) {
    b.offset = edge_offsets ? *edge_offsets : std::vector<double>(s.frames, 0.0);
    return b;
  }
  if (is_number(a.offset)) {
    b.offset.assign(s.frames, a.offset.cast<double>());
  } else {
    const auto off = float64_array(a.offset, "offset");
    if (off.ndim() == 0)
      b.offset.assign(s.frames, off.data()[0]);
    else if (off.ndim() == 1 && std::size_t(off.shape(0)) == s.frames)
      b.offset.assign(off.data(), off.data() + s.frames);
    else
      refuse(fmt::format("offset must be a number or one per frame ({},), got shape {}", s.frames, shape_text(off)));
  }
  if (edge_offsets)
    for (std::size_t f = 0; f < s.frames; ++f)
      if (std::abs((*edge_offsets)[f] - b.offset[f]) > 1e-12 * b.L)
        refuse(fmt::format("offset {:g} of frame {} differs from the box edges' a2[0] = {:g}; give one of them",
                           b.offset[f], f, (*edge_offsets)[f]));
  for (std::size_t f = 0; f < s.frames; ++f)
    if (!std::isfinite(b.offset[f])) refuse(fmt::format("offset of frame {} is not finite ({})", f, b.offset[f]));
  return b;
}

}  // namespace

void refuse(const std::string& message) { throw py::value_error(message); }

py::array_t<double, py::array::c_style> float64_array(const py::object& value, const std::string& name, int ndim) {
  if (value.is_none()) throw py::type_error(fmt::format("{} is required (a float64 numpy array)", name));
  const py::array a = py::array::ensure(value);
  if (!a) throw py::type_error(fmt::format("{} must be a float64 numpy array", name));
  if (a.dtype().kind() != 'f' || a.dtype().itemsize() != 8)
    throw py::type_error(
        fmt::format("{} must be a float64 array, got dtype {}", name, std::string(py::str(a.dtype()))));
  if (ndim >= 0 && a.ndim() != ndim)
    refuse(fmt::format("{} must have {} axes, got shape {}", name, ndim, shape_text(a)));
  return py::array_t<double, py::array::c_style>::ensure(a);
}

FrameShape frame_shape(const FrameArguments& a) {
  FrameShape s;
  const auto pos = float64_array(a.positions, "positions");
  if (pos.ndim() != 2 && pos.ndim() != 3)
    refuse(fmt::format("positions must have shape (N, d) or (frames, N, d), got shape {}", shape_text(pos)));
  s.single = pos.ndim() == 2;
  s.dimension = int(pos.shape(pos.ndim() - 1));
  if (s.dimension != 2 && s.dimension != 3)
    refuse(fmt::format("positions: the last axis is the dimension and must be 2 or 3, got shape {}", shape_text(pos)));
  s.particles = std::size_t(pos.shape(pos.ndim() - 2));
  s.frames = s.single ? 1 : std::size_t(pos.shape(0));
  if (s.particles == 0 || s.frames == 0) refuse(fmt::format("positions holds no particle, shape {}", shape_text(pos)));
  const auto vel = float64_array(a.velocities, "velocities");
  if (vel.ndim() != pos.ndim() || !std::equal(vel.shape(), vel.shape() + vel.ndim(), pos.shape()))
    refuse(fmt::format("velocities has shape {} but positions {}; they must agree", shape_text(vel), shape_text(pos)));
  const auto rad = float64_array(a.radii, "radii");
  if (rad.ndim() != 1 || std::size_t(rad.shape(0)) != s.particles)
    refuse(fmt::format("radii must have shape ({},), one per particle, got shape {}", s.particles, shape_text(rad)));
  return s;
}

double mean_diameter(const std::vector<double>& radius) {
  const auto [small, large] = std::minmax_element(radius.begin(), radius.end());
  return *small + *large;
}

template <int D>
std::vector<analysis::Snapshot<D>> snapshots(const FrameArguments& a, const FrameShape& s) {
  const auto pos = float64_array(a.positions, "positions");
  const auto vel = float64_array(a.velocities, "velocities");
  const auto rad = float64_array(a.radii, "radii");
  const BoxValues box = box_values(a, s);
  std::vector<double> radius(rad.data(), rad.data() + s.particles);
  for (double r : radius)
    if (!(std::isfinite(r) && r > 0 && r < box.L / 2))
      refuse(fmt::format("radii must be positive and below half the box length {:g}, found {:g}", box.L, r));
  std::vector<analysis::Snapshot<D>> out(s.frames);
  const std::size_t per_frame = s.particles * D;
  for (std::size_t f = 0; f < s.frames; ++f) {
    analysis::Snapshot<D>& snap = out[f];
    snap.box.L = box.L;
    snap.box.offset = box.offset[f];
    snap.radius = radius;
    snap.position.resize(s.particles);
    snap.field.resize(s.particles);
    const double* p = pos.data() + f * per_frame;
    const double* u = vel.data() + f * per_frame;
    for (std::size_t i = 0; i < s.particles; ++i)
      for (int c = 0; c < D; ++c) {
        if (!std::isfinite(p[i * D + c])) refuse(fmt::format("positions: frame {} particle {} is not finite", f, i));
        if (!std::isfinite(u[i * D + c])) refuse(fmt::format("velocities: frame {} particle {} is not finite", f, i));
        snap.position[i][c] = p[i * D + c];
        snap.field[i][c] = u[i * D + c];
      }
    for (auto& r : snap.position) r = snap.box.wrap(r);  // as the run-file reader: into the primary cell
  }
  return out;
}

template <class T>
py::array_t<T> to_numpy(const std::vector<T>& values, std::vector<py::ssize_t> shape) {
  if (shape.empty()) shape.push_back(py::ssize_t(values.size()));
  py::array_t<T> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

template std::vector<analysis::Snapshot<2>> snapshots<2>(const FrameArguments&, const FrameShape&);
template std::vector<analysis::Snapshot<3>> snapshots<3>(const FrameArguments&, const FrameShape&);
template py::array_t<double> to_numpy<double>(const std::vector<double>&, std::vector<py::ssize_t>);
template py::array_t<std::int64_t> to_numpy<std::int64_t>(const std::vector<std::int64_t>&, std::vector<py::ssize_t>);

}  // namespace granflow::python
