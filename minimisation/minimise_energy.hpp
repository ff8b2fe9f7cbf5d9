// Minimises the engine's energy (of a velocity-free law: Harmonic, Hertz) in place: the particles, box and
// pair list end at the minimum (with its forces and, on request, its sums
// with the virials), ready to be sheared or
// integrated. Both drivers use it: AQS after every strain step, and the
// energy-minimum start of a random packing (md with packing.relax =
// "minimise", aqs always).
#pragma once
#include <omp.h>

#include <vector>

#include "minimisation/engine_objective.hpp"
#include "minimisation/minimiser.hpp"

namespace granflow::minimisation {

template <int D, ContactLaw Law>
MinimiserResult minimise_energy(Particles<D>& p, Box<D>& box, PairList<D>& list, const Law& law, double strain,
                                Minimiser& minimiser, const MinimiserSettings& settings,
                                ContactSums<D>* sums = nullptr) {
  EngineObjective<D, Law> objective(p, box, list, law, strain);
  std::vector<double> x = objective.positions();
  const auto r = minimiser.minimise(objective, x, settings);
  // The minimum's full sums (virials too): one more evaluation at the same positions.
  if (sums) {
    const ThreadCap cap(minimiser.team_size(omp_get_max_threads()));
    *sums = energy_and_forces(p, box, list, law);
  }
  return r;
}

}  // namespace granflow::minimisation
