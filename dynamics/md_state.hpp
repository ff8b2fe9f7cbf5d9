// MdSystem <-> run-file records: md frames carry the nonaffine velocities
// (rows read from the system when written: write a frame before the next step);
// a checkpoint holds everything needed to continue bit for bit.
#pragma once
#include "dynamics/md_system.hpp"
#include "io/records.hpp"
#include "run/state_records.hpp"

namespace granflow::dynamics {

template <int D>
io::Frame md_frame(const MdSystem<D>& s) {
  const run::TagIndex index = run::tag_index(s.particles());
  io::Frame f = run::frame_of(s.particles(), s.box(), s.step(), s.time(), s.strain(), index);
  f.velocity_rows = run::tag_order_rows(s.particles().velocity, index);
  return f;
}

// A checkpoint of s without its particle arrays, which
// engine_arrays(s.particles(), s.pair_list()) views in place.
template <int D>
io::Checkpoint md_checkpoint_header(const MdSystem<D>& s) {
  io::Checkpoint c;
  run::put_engine_state(c, s.box(), s.pair_list());
  c.step = s.step();
  c.time = s.time();
  c.strain = s.strain();
  return c;
}

template <int D>
io::Checkpoint md_checkpoint(const MdSystem<D>& s) {
  return with_arrays(md_checkpoint_header(s), run::engine_arrays(s.particles(), s.pair_list()));
}

// Continues exactly where md_checkpoint() left off: same order, same list, same forces.
template <int D>
MdSystem<D> md_from_checkpoint(const io::Checkpoint& c, const MdParameters& par) {
  if (c.dimension != D) throw std::runtime_error("checkpoint dimension mismatch");
  MdSystem<D> s(run::particles_from<D>(c), Box<D>{c.box_length, c.continuous_offset}, par);
  s.restore(c.step, c.time, c.strain, run::unflatten<D>(c.build_position), c.build_offset, c.build_strain);
  return s;
}

}  // namespace granflow::dynamics
