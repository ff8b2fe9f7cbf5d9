#include "dynamics/md_setup.hpp"

#include <fmt/format.h>

#include <cmath>

namespace granflow::dynamics {

MdSetup derive_md_setup(const Config& c) {
  MdSetup s;
  s.law = SpringDashpot::from_restitution(c.contact.stiffness, c.contact.restitution);
  // The Hertzian law takes the same k and eta; its contact is softer than the
  // linear one wherever zeta R_eff < 1, so the linear t_c bounds its time step.
  s.contact_law = c.contact.law;
  s.collision_time = s.law.collision_time();
  s.time_unit = s.law.damping / s.law.stiffness;
  s.dt = c.md.dt > 0 ? c.md.dt : s.collision_time / 50.0;
  if (s.dt > s.collision_time / 10.0)
    throw ConfigError(fmt::format("md.dt = {}: must be <= t_c/10 = {:.6g} (t_c = {:.6g} for these contact parameters)",
                                  c.md.dt, s.collision_time / 10.0, s.collision_time));
  if (s.dt > s.collision_time / 20.0)
    s.warnings.push_back(
        fmt::format("md.dt = {} is above t_c/20 = {:.6g}: collisions are resolved by fewer than 20 steps", s.dt,
                    s.collision_time / 20.0));
  if (c.shear.rate > 0 && s.time_unit <= 0)
    throw ConfigError(
        "shear.rate is in units of 1/t0 with t0 = eta/k_s, which is zero for contact.restitution = 1: "
        "use restitution < 1 or shear.rate = 0");
  s.gammadot = s.time_unit > 0 ? c.shear.rate / s.time_unit : 0.0;
  s.scheme = c.shear.scheme;
  if (c.md.steps > 0) {
    s.steps = c.md.steps;
  } else if (s.gammadot > 0) {
    const double steps = std::ceil(c.shear.strain / (s.gammadot * s.dt) - 1e-9);
    // Beyond 2^53 steps a run would outlast any machine (and the count no longer fits the step counters).
    constexpr double kMaxSteps = 9007199254740992.0;
    if (!(steps <= kMaxSteps))
      throw ConfigError(
          fmt::format("shear.strain = {:g} at shear.rate = {:g} and md.dt = {:g} needs {:.3g} steps, "
                      "more than {:.3g}: lower shear.strain or raise shear.rate",
                      c.shear.strain, c.shear.rate, s.dt, steps, kMaxSteps));
    s.steps = std::int64_t(steps);
    if (s.steps <= 0)
      throw ConfigError(fmt::format("shear.strain = {}: gives a run of zero steps; must be > 0", c.shear.strain));
  } else {
    throw ConfigError("md.steps = 0 with shear.rate = 0: an unsheared run needs its length in md.steps (> 0)");
  }
  if (c.output.snapshot_every > 0) {
    if (s.gammadot > 0)
      s.snapshot_interval = std::max<std::int64_t>(1, std::llround(c.output.snapshot_every / (s.gammadot * s.dt)));
    else
      s.warnings.push_back(
          "output.snapshot_every is a strain interval and shear.rate = 0: only the last frame is stored");
  }
  return s;
}

}  // namespace granflow::dynamics
