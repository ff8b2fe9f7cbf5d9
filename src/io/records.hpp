// Plain, dimension-agnostic records exchanged between the drivers and the
// run-file layer. Arrays are flat (N*d, row i = particle with tag i).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace granflow {

// Per-particle constants and the provenance written once per run file.
struct RunHeader {
  int dimension = 3;
  double box_length = 0;             // L
  std::vector<int> species;          // tag order; 0 = small, 1 = large
  std::vector<double> radius;        // tag order
  std::string config_toml;           // full resolved config
  std::string mode;                  // "md", later "aqs"
  std::vector<std::pair<std::string, std::string>> provenance;  // name -> value
};

// Observables of one state (pressure tensors flat d*d, row-major P[a*d+b]).
struct StateObservables {
  double potential_energy = 0;
  double kinetic_energy = 0;
  std::vector<double> pressure_tensor;          // total
  std::vector<double> pressure_tensor_kinetic;
  std::vector<double> pressure_tensor_elastic;
  std::vector<double> pressure_tensor_damping;
  double pressure = 0;       // tr(P)/d
  double shear_stress = 0;   // -(P_xy + P_yx)/2
  double coordination = 0;   // 2 N_contacts / N
  double coordination_no_rattlers = 0;
};

// A stored frame (H5MD particles + observables group).
struct Frame {
  std::int64_t step = 0;
  double time = 0;
  double strain = 0;
  double lees_edwards_offset = 0;   // wrapped into [-L/2, L/2)
  std::vector<double> position;     // wrapped, tag order
  std::vector<double> velocity;     // nonaffine velocity, tag order
  StateObservables observables;
};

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
  double lees_edwards_offset = 0;   // continuous (not wrapped) offset
  std::vector<std::int64_t> tag;
  std::vector<int> species;
  std::vector<double> radius;
  std::vector<double> position;     // N*d
  std::vector<double> velocity;     // N*d
  std::vector<double> force;        // N*d
  std::vector<double> build_position;  // N*d, positions at the last pair-list build
  double build_offset = 0;          // offset at the last build
  double build_strain = 0;          // strain at the last build
  std::int64_t frames_written = 0;
  std::int64_t samples_written = 0;
};

// An initial state read from a file (xyz, LAMMPS data, granflow run/checkpoint).
struct InitialState {
  int dimension = 3;
  double box_length = 0;
  double lees_edwards_offset = 0;
  double strain = 0;
  std::vector<double> position;   // N*d
  std::vector<double> velocity;   // N*d, nonaffine
  std::vector<double> radius;
  std::vector<int> species;
};

}  // namespace granflow
