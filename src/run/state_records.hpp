// Between the engine's state (internal order, continuous offset) and the
// run-file records (tag order, folded offset): the conversions every driver
// uses for its header, frames, checkpoints and initial states.
#pragma once
#include <omp.h>

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "box.hpp"
#include "io/provenance.hpp"
#include "io/records.hpp"
#include "neighbours.hpp"
#include "particles.hpp"

namespace granflow::run {

template <int D>
std::vector<double> flatten(const std::vector<Vec<D>>& v) {
  std::vector<double> out(v.size() * D);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < D; ++a) out[i * D + a] = v[i][a];
  return out;
}

// The same values in place: Vec<D> is D packed doubles.
template <int D>
std::span<const double> flat_view(const std::vector<Vec<D>>& v) {
  static_assert(sizeof(Vec<D>) == D * sizeof(double), "Vec<D> must be D packed doubles");
  return {reinterpret_cast<const double*>(v.data()), v.size() * D};
}

template <int D>
std::vector<Vec<D>> unflatten(const std::vector<double>& v) {
  std::vector<Vec<D>> out(v.size() / D);
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int a = 0; a < D; ++a) out[i][a] = v[i * D + a];
  return out;
}

template <int D>
// `libraries`: the driver's own library versions, added to the provenance.
io::RunHeader run_header(const Particles<D>& p, double box_length, const std::string& config_toml,
                         const std::string& mode, const io::RunContents& contents, const std::string& command_line,
                         const std::vector<std::pair<std::string, std::string>>& libraries = {}) {
  io::RunHeader h;
  h.dimension = D;
  h.contents = contents;
  h.box_length = box_length;
  h.species.resize(p.size());
  h.radius.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    h.species[p.tag[i]] = p.species[i];
    h.radius[p.tag[i]] = p.radius[i];
  }
  h.config_toml = config_toml;
  h.mode = mode;
  h.provenance = io::provenance(command_line, omp_get_max_threads());
  h.provenance.insert(h.provenance.end(), libraries.begin(), libraries.end());
  return h;
}

// index[t]: the internal index of tag t (Particles::index_of_tag), shared
// by the rows of one frame.
using TagIndex = std::shared_ptr<const std::vector<std::uint32_t>>;

template <int D>
TagIndex tag_index(const Particles<D>& p) {
  return std::make_shared<const std::vector<std::uint32_t>>(p.index_of_tag());
}

// Rows of v (internal order) in tag order, each as map(v[i]), read from v
// when asked for.
template <int D, class Map = std::identity>
io::ParticleRows tag_order_rows(const std::vector<Vec<D>>& v, TagIndex index, Map map = {}) {
  return [&v, index, map](std::int64_t first, std::int64_t count, double* out) {
    for (std::int64_t t = first; t < first + count; ++t) {
      const Vec<D> r = map(v[(*index)[t]]);
      for (int a = 0; a < D; ++a) *out++ = r[a];
    }
  };
}

// A frame of positions wrapped into the cell of the folded offset, in tag
// order; the driver adds its field (velocity or displacement) and
// observables. The positions are rows read from p when the frame is
// written, so it must be written before p changes.
template <int D>
io::Frame frame_of(const Particles<D>& p, const Box<D>& box, std::int64_t step, double time, double strain,
                   TagIndex index = nullptr) {
  io::Frame fr;
  fr.step = step;
  fr.time = time;
  fr.strain = strain;
  Box<D> folded = box;
  folded.offset = box.wrapped_offset();
  fr.lees_edwards_offset = folded.offset;
  fr.position_rows =
      tag_order_rows(p.position, index ? index : tag_index(p), [folded](const Vec<D>& r) { return folded.wrap(r); });
  return fr;
}

// What every driver's checkpoint holds of the engine: the box and the pair
// list's build, and views of the particle arrays and build positions
// (internal order: a resumed run keeps it).
template <int D>
void put_engine_state(io::Checkpoint& c, const Box<D>& box, const PairList<D>& list) {
  c.dimension = D;
  c.box_length = box.L;
  c.continuous_offset = box.offset;
  c.build_offset = list.build_offset();
  c.build_strain = list.build_strain();
}

template <int D>
io::CheckpointArrays engine_arrays(const Particles<D>& p, const PairList<D>& list) {
  return {p.tag,
          p.species,
          p.radius,
          flat_view(p.position),
          flat_view(p.velocity),
          flat_view(p.force),
          flat_view(list.build_position()),
          {}};
}

template <int D>
Particles<D> particles_from(const io::Checkpoint& c) {
  Particles<D> p;
  p.resize(c.tag.size());
  p.tag = c.tag;
  p.species = c.species;
  p.radius = c.radius;
  p.position = unflatten<D>(c.position);
  p.velocity = unflatten<D>(c.velocity);
  p.force = unflatten<D>(c.force);
  return p;
}

template <int D>
Particles<D> particles_from(const io::InitialState& s) {
  Particles<D> p;
  const std::size_t n = s.radius.size();
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.tag[i] = std::int64_t(i);
    p.radius[i] = s.radius[i];
    p.species[i] = s.species[i];
    for (int a = 0; a < D; ++a) {
      p.position[i][a] = s.position[i * D + a];
      p.velocity[i][a] = s.velocity[i * D + a];
    }
  }
  return p;
}

}  // namespace granflow::run
