#include "minimisation/aqs/aqs_setup.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace granflow::aqs {

double reachable_force_tolerance(double stiffness, double max_radius) {
  return 16.0 * std::numeric_limits<double>::epsilon() * stiffness * 2.0 * max_radius;
}

AqsSetup derive_aqs_setup(const Config& c, double max_radius) {
  const AqsConfig& a = c.aqs;
  const MinimiseConfig& m = c.minimise;
  AqsSetup s;
  s.law = Harmonic{c.contact.stiffness};
  s.contact_law = c.contact.law;
  if (a.refine && a.min_strain_step >= a.strain_step)
    throw ConfigError(
        fmt::format("aqs.min_strain_step = {} must be smaller than aqs.strain_step = {} when aqs.refine "
                    "= true (the refinement bisects the step down to it)",
                    a.min_strain_step, a.strain_step));
  if (a.max_strain_step > 0 && a.max_strain_step < a.strain_step)
    throw ConfigError(fmt::format("aqs.max_strain_step = {} must be 0 (no adaptive step) or >= aqs.strain_step = {}",
                                  a.max_strain_step, a.strain_step));
  if (a.max_strain_step > 0 && !a.refine)
    throw ConfigError(
        fmt::format("aqs.max_strain_step = {} (the adaptive step) needs aqs.refine = true: it bisects "
                    "the events down to aqs.min_strain_step",
                    a.max_strain_step));
  if (a.tolerance_kind == ToleranceBasis::absolute) {
    const double reachable = reachable_force_tolerance(c.contact.stiffness, max_radius);
    if (m.force_tolerance < reachable)
      throw ConfigError(
          fmt::format("minimise.force_tolerance = {:g} is below what double precision can reach for this "
                      "system (about {:.2g} = 16 eps k_s 2 R_max): use a value >= {:.2g}",
                      m.force_tolerance, reachable, reachable));
  } else if (m.force_tolerance < 16.0 * std::numeric_limits<double>::epsilon()) {
    throw ConfigError(
        fmt::format("minimise.force_tolerance = {:g} (relative) is below what double precision can reach "
                    "(about {:.2g} of the mean contact force): use a value >= that",
                    m.force_tolerance, 16.0 * std::numeric_limits<double>::epsilon()));
  }
  s.settings.convergence.tolerance = m.force_tolerance;
  s.settings.convergence.kind = a.tolerance_kind == ToleranceBasis::relative ? minimisation::ToleranceKind::relative
                                                                             : minimisation::ToleranceKind::absolute;
  s.settings.convergence.measure = a.force_norm == ForceNorm::two_norm ? minimisation::ForceMeasure::two_norm
                                                                       : minimisation::ForceMeasure::max_particle;
  s.settings.max_iterations = m.max_iterations;
  s.settings.max_force_evaluations = std::max<std::int64_t>(m.max_iterations, 10 * m.max_iterations);
  // A strain step's minimisation starts one small affine step from a
  // minimum; there FIRE 2.0 pays with a larger dt_max and weaker initial
  // mixing than its random-start defaults: 15-16% fewer force evaluations
  // per step on 3D packings at phi 0.66, N = 1024 and 4096
  // (bench/run_aqs_vs_lammps.sh state, 10-20 steps; alpha_start 0.05-0.25,
  // f_alpha 0.99-0.995, n_delay 5-20 and dt_max 0.2-1.5 scanned). dt_max 0.6
  // already oscillated (14x the evaluations): 0.5 is at the edge, so the
  // random start (larger forces, stiffer transients) keeps the defaults.
  s.step_settings = s.settings;
  s.step_settings.fire.dt_max = 0.5;
  s.step_settings.fire.alpha_start = 0.1;
  s.steps = std::int64_t(std::ceil(a.strain / a.strain_step - 1e-9));
  if (a.max_strain_step > 0)  // the adaptive step's largest: strain_step * 2^k <= max_strain_step
    while (a.strain_step * double(2 * s.max_steps_per_move) <= a.max_strain_step * (1 + 1e-12))
      s.max_steps_per_move *= 2;
  if (s.steps <= 0) throw ConfigError(fmt::format("aqs.strain = {}: gives no AQS step; must be > 0", a.strain));
  return s;
}

}  // namespace granflow::aqs
