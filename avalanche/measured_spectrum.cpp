#include "avalanche/measured_spectrum.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "io/h5.hpp"

namespace granflow::avalanche {

MeasuredSpectrum read_measured_spectrum(const std::filesystem::path& path) {
  MeasuredSpectrum m;
  m.path = path;
  const h5::File file = h5::open_file(path, /*writable=*/false);
  if (!h5::exists(file, "/analysis/spectrum"))
    throw IoError(fmt::format("'{}' has no /analysis/spectrum: not a granflow analyze output", path.string()));
  const h5::Group spectrum = h5::open_group(file, "/analysis/spectrum");
  if (!h5::has_attribute(spectrum, "exponent"))
    throw IoError(fmt::format("'{}': /analysis/spectrum has no attribute 'exponent'", path.string()));
  m.exponent = h5::read_attribute<double>(spectrum, "exponent");
  m.stderr_ = h5::has_attribute(spectrum, "exponent_stderr") ? h5::read_attribute<double>(spectrum, "exponent_stderr")
                                                             : std::numeric_limits<double>::quiet_NaN();
  for (const char* group : {"/granflow/provenance", "/analysis"})
    if (m.route.empty() && h5::exists(file, group)) {
      const h5::Group g = h5::open_group(file, group);
      if (h5::has_attribute(g, "mode")) m.route = h5::read_attribute<std::string>(g, "mode");
    }
  return m;
}

CombinedExponent combine_measured(const std::vector<MeasuredSpectrum>& files, const std::string& route) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<const MeasuredSpectrum*> use;
  for (const auto& f : files)
    if (f.route.empty() || f.route == route) use.push_back(&f);
  CombinedExponent c{nan, nan, use.size()};
  if (use.empty()) return c;
  bool all_errors = true;
  for (const auto* f : use) all_errors = all_errors && std::isfinite(f->stderr_) && f->stderr_ > 0;
  if (all_errors) {
    double sw = 0, swx = 0;
    for (const auto* f : use) {
      const double w = 1 / (f->stderr_ * f->stderr_);
      sw += w;
      swx += w * f->exponent;
    }
    c.value = swx / sw;
    c.stderr_ = std::sqrt(1 / sw);
    return c;
  }
  double sum = 0;
  for (const auto* f : use) sum += f->exponent;
  c.value = sum / static_cast<double>(use.size());
  if (use.size() > 1) {
    double var = 0;
    for (const auto* f : use) var += (f->exponent - c.value) * (f->exponent - c.value);
    c.stderr_ = std::sqrt(var / static_cast<double>(use.size() - 1) / static_cast<double>(use.size()));
  }
  return c;
}

}  // namespace granflow::avalanche
