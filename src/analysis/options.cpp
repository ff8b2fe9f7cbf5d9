#include "analysis/options.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "errors.hpp"

namespace granflow::analysis {

namespace {

bool positive(double v) { return v > 0; }
bool non_negative(double v) { return v >= 0; }
bool angle(double v) { return v > 0 && v < M_PI; }
bool tolerance(double v) { return v >= 1e-15 && v < 1e-2; }

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

double NumericOption::value(const AnalysisOptions& o) const {
  return std::visit([&](auto m) { return double(o.*m); }, member);
}

const std::vector<NumericOption>& numeric_options() {
  using O = AnalysisOptions;
  static const std::vector<NumericOption> options{
      {"--k-max", "k_max", "largest shell centre of the spectrum [1/length]", &O::k_max, true, Scaling::wavenumber,
       positive, "positive"},
      {"--fit-k-min", "fit_k_min", "fit range of E(k) ~ k^beta, lower end (default 2 pi / L)", &O::fit_k_min, false,
       Scaling::none, nullptr, ""},
      {"--fit-k-max", "fit_k_max", "fit range of E(k) ~ k^beta, upper end", &O::fit_k_max, true, Scaling::wavenumber,
       nullptr, ""},
      {"--nufft-tolerance", "nufft_tolerance", "accuracy of the fast spectrum", &O::nufft_tolerance, true,
       Scaling::none, tolerance, "in [1e-15, 1e-2)"},
      {"--r-max", "r_max", "range of C(r) (default L / 2)", &O::r_max, false, Scaling::none, nullptr, ""},
      {"--dr", "dr", "bin width of C(r)", &O::dr, true, Scaling::none, positive, "positive"},
      {"--xi-r-min", "xi_r_min", "start of the exponential tail fit of C(r)", &O::xi_r_min, true, Scaling::length,
       nullptr, ""},
      {"--cg-cut", "cg_cut", "truncation radius of the coarse-graining kernel", &O::cg_cut, true, Scaling::length,
       positive, "positive"},
      {"--theta-c", "theta_c", "vortex-cluster angle threshold in radians, in (0, pi)", &O::theta_c, true,
       Scaling::none, angle, "in (0, pi)"},
      {"--cluster-min-size", "cluster_min_size",
       "smallest cluster size in the likelihood fit (0: chosen by the Kolmogorov-Smirnov distance)",
       &O::cluster_min_size, true, Scaling::none, non_negative, ">= 0 (0: chosen by the Kolmogorov-Smirnov distance)"},
      {"--cluster-bootstrap", "cluster_bootstrap", "bootstrap replicates over snapshots for the cluster fit's errors",
       &O::cluster_bootstrap, true, Scaling::none, non_negative, ">= 0"},
  };
  return options;
}

void check_options(const AnalysisOptions& o) {
  for (const NumericOption& opt : numeric_options())
    if (opt.valid && !opt.valid(opt.value(o)))
      throw UsageError(fmt::format("{} must be {}, got {:g}", opt.flag, opt.requirement, opt.value(o)));
  if (!(o.cg_width > 0))
    throw UsageError(fmt::format("the coarse-graining width must be positive, got {:g}", o.cg_width));
  if (o.pdf_bins < 2) throw UsageError("the PDF needs at least 2 bins");
}

AnalysisOptions with_mean_diameter(AnalysisOptions o, double d_m, const std::set<std::string>& given) {
  const double scale = d_m / kMeanDiameter;
  for (const NumericOption& opt : numeric_options()) {
    if (opt.scaling == Scaling::none || given.count(opt.flag)) continue;
    double& value = o.*std::get<double AnalysisOptions::*>(opt.member);
    value = opt.scaling == Scaling::wavenumber ? value / scale : value * scale;
  }
  o.cg_width *= scale;  // the kernel's width is d_m itself, never an option
  return o;
}

nlohmann::json options_json(const AnalysisOptions& o, double r_max) {
  nlohmann::json j;
  for (const NumericOption& opt : numeric_options()) {
    if (std::holds_alternative<int AnalysisOptions::*>(opt.member))
      j[opt.key] = o.*std::get<int AnalysisOptions::*>(opt.member);
    else
      j[opt.key] = number(opt.value(o));
  }
  j["r_max"] = r_max;
  j["from_strain"] = number(o.from_strain);
  j["to_strain"] = number(o.to_strain);
  std::vector<std::string> parts;
  for (Part p : o.parts) parts.emplace_back(part_name(p));
  std::sort(parts.begin(), parts.end());
  j["parts"] = parts;
  j["keep_fields"] = o.keep_fields;
  j["direct_spectrum"] = o.direct_spectrum;
  j["xi_r_max"] = number(o.xi_r_max);
  j["cg_width"] = o.cg_width;
  j["pdf_bins"] = o.pdf_bins;
  return j;
}

}  // namespace granflow::analysis
