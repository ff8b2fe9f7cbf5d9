// Plain, dimension-agnostic records exchanged between the drivers and the
// run-file layer. Arrays are flat (N*d, row i = particle with tag i).
#pragma once
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "state_observables.hpp"

namespace granflow::io {

// What a driver's frames and series hold (the run-file contract): md frames
// carry nonaffine velocities and a time; aqs frames carry the nonaffine
// displacement since the previous frame and have no time.
struct RunContents {
  bool velocity = true;
  bool displacement = false;
  bool time = true;

  static RunContents md() { return {true, false, true}; }
  static RunContents aqs() { return {false, true, false}; }
};

// One resume of a run, recorded in its provenance.
struct ResumeRecord {
  std::string time, command_line;
  int threads = 0;
};

// Per-particle constants and the provenance written once per run file.
struct RunHeader {
  int dimension = 3;
  RunContents contents;
  double box_length = 0;                                        // L
  std::vector<int> species;                                     // tag order; 0 = small, 1 = large
  std::vector<double> radius;                                   // tag order
  std::string config_toml;                                      // full resolved config
  std::string mode;                                             // "md", later "aqs"
  std::vector<std::pair<std::string, std::string>> provenance;  // name -> value
};

// A stored frame (H5MD particles + observables group).
// Rows [first, first + count) of a particle array in tag order (d values
// a row) written to out: how a driver hands the writer a frame's array
// without a whole tag-order copy (the writer asks block by block).
using ParticleRows = std::function<void(std::int64_t first, std::int64_t count, double* out)>;

struct Frame {
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  double lees_edwards_offset = 0;    // wrapped into [-L/2, L/2)
  std::vector<double> position;      // wrapped, tag order
  std::vector<double> velocity;      // nonaffine velocity, tag order (md)
  std::vector<double> displacement;  // nonaffine displacement since the previous frame, tag order (aqs)
  // Set instead of the array of the same name (which then stays empty).
  ParticleRows position_rows, velocity_rows;
  StateObservables observables;
};

// The whole array of `rows`: n rows of d values.
inline std::vector<double> all_rows(const ParticleRows& rows, std::int64_t n, int d) {
  std::vector<double> out(std::size_t(n) * std::size_t(d));
  if (n > 0) rows(0, n, out.data());
  return out;
}

// One dense time-series sample (/granflow/series).
struct Sample {
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  StateObservables observables;
};

// Everything needed to continue a run bit for bit. Arrays are in the
// engine's internal (sorted) order; `tag` maps internal index -> tag.
struct Checkpoint {
  std::string config_toml;
  int dimension = 3;
  double box_length = 0;
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  double continuous_offset = 0;  // the offset as the engine holds it (not folded)
  std::vector<std::uint32_t> tag;
  std::vector<std::uint8_t> species;
  std::vector<double> radius;
  std::vector<double> position;        // N*d
  std::vector<double> velocity;        // N*d
  std::vector<double> force;           // N*d
  std::vector<double> build_position;  // N*d, positions at the last pair-list build
  double build_offset = 0;             // offset at the last build
  double build_strain = 0;             // strain at the last build
  std::int64_t frames_written = 0;
  std::int64_t samples_written = 0;
  // Driver-defined reference state (aqs: positions of the last frame, tag
  // order, and its strain), for the displacement of the next frame.
  std::vector<double> reference_position;
  double reference_strain = 0;
  // Rows of the driver's own tables (e.g. aqs steps and events) at the checkpoint.
  std::vector<std::pair<std::string, std::int64_t>> table_rows;
};

// A checkpoint's particle arrays as its writer reads them: views of a
// driver's state, or of a Checkpoint's own vectors (arrays_of), so that a
// save copies no particle data.
struct CheckpointArrays {
  std::span<const std::uint32_t> tag;
  std::span<const std::uint8_t> species;
  std::span<const double> radius, position, velocity, force, build_position, reference_position;
};

inline CheckpointArrays arrays_of(const Checkpoint& c) {
  return {c.tag, c.species, c.radius, c.position, c.velocity, c.force, c.build_position, c.reference_position};
}

// c with its own copies of the arrays.
inline Checkpoint with_arrays(Checkpoint c, const CheckpointArrays& a) {
  c.tag.assign(a.tag.begin(), a.tag.end());
  c.species.assign(a.species.begin(), a.species.end());
  c.radius.assign(a.radius.begin(), a.radius.end());
  c.position.assign(a.position.begin(), a.position.end());
  c.velocity.assign(a.velocity.begin(), a.velocity.end());
  c.force.assign(a.force.begin(), a.force.end());
  c.build_position.assign(a.build_position.begin(), a.build_position.end());
  c.reference_position.assign(a.reference_position.begin(), a.reference_position.end());
  return c;
}

// Frees c's particle arrays, keeping its clocks and counters (all a run
// file's reopen reads), once a driver's state is built from them.
inline void drop_arrays(Checkpoint& c) {
  const auto drop = [](auto& v) { std::remove_reference_t<decltype(v)>().swap(v); };
  drop(c.tag);
  drop(c.species);
  drop(c.radius);
  drop(c.position);
  drop(c.velocity);
  drop(c.force);
  drop(c.build_position);
  drop(c.reference_position);
}

// An initial state read from a file (xyz, LAMMPS data, granflow run/checkpoint).
struct InitialState {
  int dimension = 3;
  double box_length = 0;
  double lees_edwards_offset = 0;
  double strain = 0;
  std::vector<double> position;  // N*d
  std::vector<double> velocity;  // N*d, nonaffine
  std::vector<double> radius;
  std::vector<int> species;
};

}  // namespace granflow::io
