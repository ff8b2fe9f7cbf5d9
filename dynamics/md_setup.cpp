#include "dynamics/md_setup.hpp"

#include <fmt/format.h>

#include <cmath>

namespace granflow {

double max_volume_fraction(int dimension) {
  return dimension == 3 ? M_PI / (3.0 * std::sqrt(2.0)) : M_PI / (2.0 * std::sqrt(3.0));
}

MdSetup derive_md_setup(const Config& c) {
  MdSetup s;
  s.law = SpringDashpot::from_restitution(c.contact.stiffness, c.contact.restitution);
  s.collision_time = s.law.collision_time();
  s.time_unit = s.law.damping / s.law.stiffness;
  s.dt = c.md.dt > 0 ? c.md.dt : s.collision_time / 50.0;
  if (s.dt > s.collision_time / 10.0)
    throw ConfigError(fmt::format("md.dt = {}: must be <= t_c/10 = {:.6g} (t_c = {:.6g} for these contact parameters)",
                                  c.md.dt, s.collision_time / 10.0, s.collision_time));
  if (s.dt > s.collision_time / 20.0)
    s.warnings.push_back(fmt::format("md.dt = {} is above t_c/20 = {:.6g}: collisions are resolved by fewer than 20 steps",
                                     s.dt, s.collision_time / 20.0));
  if (c.shear.rate > 0 && s.time_unit <= 0)
    throw ConfigError("shear.rate is in units of 1/t0 with t0 = eta/k_s, which is zero for contact.restitution = 1: "
                      "use restitution < 1 or shear.rate = 0");
  s.gammadot = s.time_unit > 0 ? c.shear.rate / s.time_unit : 0.0;
  s.scheme = c.shear.scheme == "affine-remap" ? ShearScheme::affine_remap : ShearScheme::sllod;
  if (c.md.steps > 0) {
    s.steps = c.md.steps;
  } else if (s.gammadot > 0) {
    s.steps = std::int64_t(std::ceil(c.shear.strain / (s.gammadot * s.dt) - 1e-9));
    if (s.steps <= 0) throw ConfigError(fmt::format("shear.strain = {}: gives a run of zero steps; must be > 0", c.shear.strain));
  } else {
    throw ConfigError("md.steps = 0 with shear.rate = 0: an unsheared run needs its length in md.steps (> 0)");
  }
  if (c.output.snapshot_every > 0) {
    if (s.gammadot > 0)
      s.snapshot_interval = std::max<std::int64_t>(1, std::llround(c.output.snapshot_every / (s.gammadot * s.dt)));
    else
      s.warnings.push_back("output.snapshot_every is a strain interval and shear.rate = 0: only the last frame is stored");
  }
  const double phi_max = max_volume_fraction(c.system.dimension);
  if (c.system.initial == "random" && c.system.volume_fraction >= phi_max)
    throw ConfigError(fmt::format("system.volume_fraction = {}: too dense to pack in {}D; must be < {:.4f}",
                                  c.system.volume_fraction, c.system.dimension, phi_max));
  return s;
}

void check_box_size(const Config& c, double box_length, double large_radius) {
  const double needed = 2.0 * (2.0 * large_radius + c.md.skin);
  if (box_length < needed)
    throw ConfigError(fmt::format(
        "box side L = {:.4g} is smaller than 2 (2 R_L + md.skin) = {:.4g}: use more particles (system.particles), "
        "a lower system.volume_fraction or a smaller md.skin",
        box_length, needed));
}

}  // namespace granflow
