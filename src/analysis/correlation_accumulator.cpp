#include "analysis/correlation_accumulator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "analysis/spectrum_accumulator.hpp"
#include "io/h5.hpp"

namespace granflow::analysis {

void CorrelationAccumulator::merge_from(const CorrelationAccumulator& b) {
  rows_.insert(rows_.end(), b.rows_.begin(), b.rows_.end());
}

void CorrelationAccumulator::finish(const Accumulators& earlier) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  r_ = CorrelationResults{};
  CorrelationResults& r = r_;
  if (rows_.empty()) {
    r.xi = r.xi_pair = r.xi_field = {kNaN, kNaN, 0};
    return;
  }
  const AnalysisOptions& o = setup_.options;
  const int d = setup_.dimension;
  const double L = setup_.box_length;
  PairSums pooled;
  for (const PairSums& p : rows_) pooled.add(p);
  for (std::size_t b = 0; b < pooled.count.size(); ++b) r.r.push_back((b + 0.5) * o.dr);
  r.c_pair = pair_correlation(pooled);
  r.c_pair_stderr = pair_correlation_stderr(pooled);
  const double rho = double(setup_.particles) / std::pow(L, d);
  r.c = density_weighted_correlation(pooled, d, rho, o.dr);
  r.c_stderr = density_weighted_correlation_stderr(pooled, d, rho, o.dr);
  const double hi = std::isnan(o.xi_r_max) ? setup_.r_max : o.xi_r_max;
  r.xi = fit_weighted_exponential_tail(r.r, r.c, r.c_stderr, o.xi_r_min, hi);
  r.xi_pair = fit_exponential_tail(r.r, r.c_pair, o.xi_r_min, hi);
  const SpectrumAccumulator* spectrum = find_accumulator<SpectrumAccumulator>(earlier);
  if (!spectrum || spectrum->results().e.empty()) {
    r.xi_field = {kNaN, kNaN, 0};
    return;
  }
  const SpectrumResults& s = spectrum->results();
  ShellPower power;
  const double snapshots = double(spectrum->snapshots());
  power.particles = double(setup_.particles);
  power.volume = std::pow(L, d);
  power.mean_u2 = pooled.u2_sum / double(pooled.particles);
  for (std::size_t m = 0; m < s.e.size(); ++m) {
    power.k.push_back(s.k_mean[m]);
    power.mode_power.push_back(2 * s.e[m] / rho);  // e = (rho / 2) |du_hat|^2
    power.modes.push_back(double(s.k_count[m]) / snapshots);
  }
  r.c_field = field_correlation(d, power, r.r);
  r.xi_field = fit_exponential_tail(r.r, r.c_field, o.xi_r_min, hi);
}

void CorrelationAccumulator::write(hid_t root) const {
  const CorrelationResults& r = r_;
  const io::h5::Group g = io::h5::create_group(root, "correlation", true);
  write_vector(g, "r", r.r);
  write_vector(g, "C", r.c);
  write_vector(g, "C_stderr", r.c_stderr);
  write_vector(g, "C_pair", r.c_pair);
  write_vector(g, "C_pair_stderr", r.c_pair_stderr);
  if (!r.c_field.empty()) write_vector(g, "C_field", r.c_field);
  std::vector<double> dot, u2;
  std::vector<std::int64_t> count;
  for (const auto& row : rows_) {
    dot.insert(dot.end(), row.dot_sum.begin(), row.dot_sum.end());
    count.insert(count.end(), row.count.begin(), row.count.end());
    u2.push_back(row.u2_sum);
  }
  const hsize_t s = rows_.size(), b = r.r.size();
  io::h5::write_dataset<double>(g, "pair_dot_sum", {s, b}, dot);
  io::h5::write_dataset<std::int64_t>(g, "pair_count", {s, b}, count);
  io::h5::write_dataset<double>(g, "u2_sum", {s}, u2);
  io::h5::write_attribute(g, "xi_s", r.xi.xi);
  io::h5::write_attribute(g, "xi_s_stderr", r.xi.xi_stderr);
  io::h5::write_attribute(g, "xi_s_points", r.xi.points);
  io::h5::write_attribute(g, "xi_s_r_min", r.xi.r_min);
  io::h5::write_attribute(g, "xi_s_r_max", r.xi.r_max);
  io::h5::write_attribute(g, "xi_s_method",
                          std::string("exponential fit of C(r) weighted by the bin errors, from "
                                      "--xi-r-min to where C falls below 2 standard errors"));
  io::h5::write_attribute(g, "xi_s_pair", r.xi_pair.xi);
  io::h5::write_attribute(g, "xi_s_pair_stderr", r.xi_pair.xi_stderr);
  io::h5::write_attribute(g, "C_definition",
                          std::string("sum_(i!=j) du_i . du_j delta(r - r_ij) / (N rho V_shell <|du|^2>)"));
  io::h5::write_attribute(g, "C_field_definition",
                          std::string("inverse transform of |du_hat|^2 - N <|du|^2> over the shells, normalised as C"));
  io::h5::write_attribute(g, "xi_s_field", r.xi_field.xi);
  io::h5::write_attribute(g, "xi_s_field_stderr", r.xi_field.xi_stderr);
  io::h5::write_attribute(g, "r_max", setup_.r_max);
  io::h5::write_attribute(g, "dr", setup_.options.dr);
}

void CorrelationAccumulator::summarise(nlohmann::json& j) const {
  j["xi_s"] = json_number(r_.xi.xi);
  j["xi_s_stderr"] = json_number(r_.xi.xi_stderr);
  j["xi_s_r_min"] = json_number(r_.xi.r_min);
  j["xi_s_r_max"] = json_number(r_.xi.r_max);
  j["xi_s_pair"] = json_number(r_.xi_pair.xi);
  j["xi_s_field"] = json_number(r_.xi_field.xi);
}

std::vector<TableRow> CorrelationAccumulator::table() const {
  return {{fmt::format("xi_S from C(r), r in [{:.3g}, {:.3g}] [2 R_S]", r_.xi.r_min, r_.xi.r_max), r_.xi.xi,
           r_.xi.xi_stderr},
          {"xi_S from C_pair [2 R_S]", r_.xi_pair.xi, r_.xi_pair.xi_stderr},
          {"xi_S from C_field [2 R_S]", r_.xi_field.xi, r_.xi_field.xi_stderr}};
}

}  // namespace granflow::analysis
