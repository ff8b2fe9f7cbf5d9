#include "run/state_checks.hpp"

#include "run/state_file_config.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <cmath>

namespace granflow::run {

double max_volume_fraction(int dimension) {
  return dimension == 3 ? M_PI / (3.0 * std::sqrt(2.0)) : M_PI / (2.0 * std::sqrt(3.0));
}

void check_box_size(const Config& c, double box_length, double large_radius) {
  const double needed = 2.0 * (2.0 * large_radius + c.md.skin);
  if (box_length < needed)
    throw ConfigError(fmt::format(
        "box side L = {:.4g} is smaller than 2 (2 R_L + md.skin) = {:.4g}: use more particles (system.particles), "
        "a lower system.volume_fraction or a smaller md.skin",
        box_length, needed));
}

}  // namespace granflow::run

#include "io/initial_state.hpp"
#include "packing.hpp"

namespace granflow::run {

// The engine takes about 230 bytes a particle at large N (bench/RESULTS.md);
// a run that cannot fit in this machine's memory is refused before it
// allocates, naming the key.
void check_memory(std::int64_t particles) {
  constexpr double kBytesPerParticle = 230;
  const double page = double(::sysconf(_SC_PAGESIZE)), pages = double(::sysconf(_SC_PHYS_PAGES));
  if (page <= 0 || pages <= 0) return;  // unknown: let the allocation decide
  const double needed = kBytesPerParticle * double(particles), have = page * pages;
  if (needed > have)
    throw ConfigError(fmt::format("system.particles = {} needs about {:.3g} GB of memory; this machine has {:.3g} GB",
                                  particles, needed / 1e9, have / 1e9));
}

void check_initial_state(const Config& c, const io::InitialState* from_file) {
  const auto& sc = c.system;
  check_memory(from_file ? std::int64_t(from_file->radius.size()) : sc.particles);
  if (from_file) {
    double rmax = 0;
    for (double r : from_file->radius) rmax = std::max(rmax, r);
    check_box_size(c, from_file->box_length, rmax);
    return;
  }
  const double phi_max = max_volume_fraction(sc.dimension);
  if (sc.volume_fraction >= phi_max)
    throw ConfigError(fmt::format("system.volume_fraction = {}: too dense to pack in {}D; must be < {:.4f}",
                                  sc.volume_fraction, sc.dimension, phi_max));
  const double l = sc.dimension == 3 ? box_length_for<3>(sc.particles, sc.size_ratio, sc.volume_fraction)
                                     : box_length_for<2>(sc.particles, sc.size_ratio, sc.volume_fraction);
  check_box_size(c, l, kSmallRadius * sc.size_ratio);
}

std::optional<io::InitialState> load_initial_state(Config& c, const std::set<std::string>& given) {
  std::optional<io::InitialState> s;
  if (!c.system.random_start()) {
    // A granflow file records its dimension; text formats are read in system.dimension.
    s = io::read_initial_state(c.system.initial, given.count("system.dimension") ? c.system.dimension : 0,
                               c.system.dimension);
    adopt_state_file(c, given, *s);
  }
  check_initial_state(c, s ? &*s : nullptr);
  return s;
}

}  // namespace granflow::run
