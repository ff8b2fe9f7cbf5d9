#include "run/state_file_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granflow::run {

namespace {

double volume_fraction_of(const io::InitialState& s) {
  double v = 0;
  for (double r : s.radius) v += s.dimension == 3 ? 4.0 / 3.0 * M_PI * r * r * r : M_PI * r * r;
  return v / std::pow(s.box_length, s.dimension);
}

// A given value must be the file's: exactly for counts, to 1e-3 relative
// for the volume fraction and size ratio (a user types them rounded).
void agree(const std::set<std::string>& given, const char* key, double value, double file_value,
           const std::string& file, bool exact) {
  if (!given.count(key)) return;
  const bool same = exact ? value == file_value : std::abs(value - file_value) <= 1e-3 * std::abs(file_value);
  if (!same)
    throw ConfigError(fmt::format("{} = {:g} but '{}' holds {:.6g}; leave {} unset to take the file's", key, value,
                                  file, file_value, key));
}

}  // namespace

void adopt_state_file(Config& c, const std::set<std::string>& given, const io::InitialState& s) {
  auto& sc = c.system;
  const std::string& file = sc.initial;
  agree(given, "system.dimension", sc.dimension, s.dimension, file, true);
  agree(given, "system.particles", double(sc.particles), double(s.radius.size()), file, true);
  const double phi = volume_fraction_of(s);
  agree(given, "system.volume_fraction", sc.volume_fraction, phi, file, false);
  const auto [small, large] = std::minmax_element(s.radius.begin(), s.radius.end());
  const double ratio = *large / *small;
  agree(given, "system.size_ratio", sc.size_ratio, ratio, file, false);
  sc.dimension = s.dimension;
  sc.particles = std::int64_t(s.radius.size());
  if (!given.count("system.volume_fraction")) sc.volume_fraction = phi;
  if (!given.count("system.size_ratio")) sc.size_ratio = ratio;
}

void adopt_stored_state_keys(Config& c, const std::set<std::string>& given, const Config& stored) {
  if (!given.count("system.dimension")) c.system.dimension = stored.system.dimension;
  if (!given.count("system.particles")) c.system.particles = stored.system.particles;
  if (!given.count("system.volume_fraction")) c.system.volume_fraction = stored.system.volume_fraction;
  if (!given.count("system.size_ratio")) c.system.size_ratio = stored.system.size_ratio;
}

}  // namespace granflow::run
