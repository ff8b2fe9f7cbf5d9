#include "avalanche/measured_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "errors.hpp"
#include "io/format_version.hpp"
#include "io/h5.hpp"

namespace granflow::avalanche {

namespace {

// An analyze output names its inputs' drivers in provenance `input_modes`;
// its own `mode` is "analyze", which is no route. Inputs of both routes
// pooled into one spectrum belong to neither.
std::string route_of_inputs(const io::h5::File& file) {
  if (!io::h5::exists(file, "/granflow/provenance")) return {};
  const io::h5::Group provenance = io::h5::open_group(file, "/granflow/provenance");
  if (!io::h5::has_attribute(provenance, "input_modes")) return {};
  const std::vector<std::string> modes = io::h5::read_string_array_attribute(provenance, "input_modes");
  if (modes.empty()) return {};
  for (const auto& mode : modes)
    if (mode != modes.front()) return "mixed";
  return modes.front();
}

}  // namespace

MeasuredSpectrum read_measured_spectrum(const std::filesystem::path& path) {
  MeasuredSpectrum m;
  m.path = path;
  const io::h5::File file = io::h5::open_file(path, /*writable=*/false);
  io::check_format_version(file, path.string(), "granflow analyze output");
  if (!io::h5::exists(file, "/analysis/spectrum"))
    throw io::IoError(fmt::format("'{}' has no /analysis/spectrum: not a granflow analyze output", path.string()));
  const io::h5::Group spectrum = io::h5::open_group(file, "/analysis/spectrum");
  if (!io::h5::has_attribute(spectrum, "exponent"))
    throw io::IoError(fmt::format("'{}': /analysis/spectrum has no attribute 'exponent'", path.string()));
  m.exponent = io::h5::read_attribute<double>(spectrum, "exponent");
  m.stderr_ = io::h5::has_attribute(spectrum, "exponent_stderr")
                  ? io::h5::read_attribute<double>(spectrum, "exponent_stderr")
                  : std::numeric_limits<double>::quiet_NaN();
  m.route = route_of_inputs(file);
  const io::h5::Group analysis = io::h5::open_group(file, "/analysis");
  m.box_length =
      io::h5::has_attribute(analysis, "box_length") ? io::h5::read_attribute<double>(analysis, "box_length") : 0;
  m.mean_diameter =
      io::h5::has_attribute(analysis, "mean_diameter") ? io::h5::read_attribute<double>(analysis, "mean_diameter") : 0;
  return m;
}

void check_mean_diameter(const std::vector<MeasuredSpectrum>& files, double mean_diameter,
                         const std::filesystem::path& run_file) {
  for (const MeasuredSpectrum& f : files)
    if (f.mean_diameter != 0 && !(std::abs(f.mean_diameter - mean_diameter) <= 1e-9 * mean_diameter))
      throw UsageError(
          fmt::format("mixed particle sizes: '{}' analysed runs of mean diameter d_m = {:g} but '{}' has "
                      "{:g}; give the analysis files of the same runs",
                      f.path.string(), f.mean_diameter, run_file.string(), mean_diameter));
}

CombinedExponent combine_measured(const std::vector<MeasuredSpectrum>& files, const std::string& route) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double largest = -1;
  for (const auto& f : files)
    if (f.route.empty() || f.route == route) largest = std::max(largest, f.box_length);
  std::vector<const MeasuredSpectrum*> use;
  for (const auto& f : files)
    if ((f.route.empty() || f.route == route) && f.box_length == largest) use.push_back(&f);
  CombinedExponent c{nan, nan, use.size(), largest};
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

std::vector<CombinedExponent> measured_by_size(const std::vector<MeasuredSpectrum>& files, const std::string& route) {
  std::map<double, std::vector<MeasuredSpectrum>> by_size;
  for (const auto& f : files)
    if (f.route.empty() || f.route == route) by_size[f.box_length].push_back(f);
  std::vector<CombinedExponent> out;
  for (const auto& [L, same_size] : by_size) out.push_back(combine_measured(same_size, route));
  return out;
}

}  // namespace granflow::avalanche
