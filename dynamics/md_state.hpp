// MdSystem <-> run-file records: md frames carry the nonaffine velocities;
// a checkpoint holds everything needed to continue bit for bit.
#pragma once
#include "dynamics/md_system.hpp"
#include "io/records.hpp"
#include "run/state_records.hpp"

namespace granflow {

template <int D>
Frame md_frame(const MdSystem<D>& s) {
  Frame f = frame_of(s.particles(), s.box(), s.step(), s.time(), s.strain());
  f.velocity = by_tag(s.particles(), s.particles().velocity);
  return f;
}

// A checkpoint of s without its particle arrays, which md_checkpoint_arrays
// views in place.
template <int D>
Checkpoint md_checkpoint_header(const MdSystem<D>& s) {
  Checkpoint c;
  put_box(c, s.box());
  c.step = s.step();
  c.time = s.time();
  c.strain = s.strain();
  c.build_offset = s.pair_list().build_offset();
  c.build_strain = s.pair_list().build_strain();
  return c;
}

template <int D>
CheckpointArrays md_checkpoint_arrays(const MdSystem<D>& s) {
  CheckpointArrays a = particle_arrays(s.particles());
  a.build_position = flat_view(s.pair_list().build_position());
  return a;
}

template <int D>
Checkpoint md_checkpoint(const MdSystem<D>& s) {
  return with_arrays(md_checkpoint_header(s), md_checkpoint_arrays(s));
}

// Continues exactly where md_checkpoint() left off: same order, same list, same forces.
template <int D>
MdSystem<D> md_from_checkpoint(const Checkpoint& c, const MdParameters& par) {
  if (c.dimension != D) throw std::runtime_error("checkpoint dimension mismatch");
  MdSystem<D> s(particles_from<D>(c), Box<D>{c.box_length, c.continuous_offset}, par);
  s.restore(c.step, c.time, c.strain, unflatten<D>(c.build_position), c.build_offset, c.build_strain);
  return s;
}

}  // namespace granflow
