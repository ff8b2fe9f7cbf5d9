// The observables of one state (docs/physics.md section 4) as a plain record:
// what the drivers sample and the run files store. Pressure tensors are flat
// d*d, row-major P[a*d+b], in code units.
#pragma once
#include <limits>
#include <vector>

namespace granflow {

struct StateObservables {
  double potential_energy = 0;
  double kinetic_energy = 0;
  std::vector<double> pressure_tensor;  // total
  std::vector<double> pressure_tensor_kinetic;
  std::vector<double> pressure_tensor_elastic;
  std::vector<double> pressure_tensor_damping;
  double pressure = 0;      // tr(P)/d
  double shear_stress = 0;  // -(P_xy + P_yx)/2
  double coordination = 0;  // 2 N_contacts / N
  // Needs a pass of its own, so it is sampled on its own cadence: NaN where not.
  double coordination_no_rattlers = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace granflow
