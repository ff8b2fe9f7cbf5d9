#include "analysis/spectrum_accumulator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/spectrum_fit.hpp"
#include "errors.hpp"
#include "io/h5.hpp"

namespace granflow::analysis {

namespace {

// Shell spectrum -> E(k): the shell's surface times e.
double radial(int d, double k, double e) { return d == 3 ? 4 * M_PI * k * k * e : 2 * M_PI * k * e; }

// Shells whose centre lies in [lo, hi].
std::vector<int> shells_in(double dk, int shells, double lo, double hi) {
  std::vector<int> m;
  for (int s = 1; s <= shells; ++s)
    if (s * dk >= lo * (1 - 1e-9) && s * dk <= hi * (1 + 1e-9)) m.push_back(s - 1);
  return m;
}

// The exponents over windows of shell indices [first, last] inside the fit
// range: all of it, without its first or last shell, its lower and upper halves.
std::vector<std::pair<int, int>> exponent_windows(int first, int last) {
  const int half = std::max(2, (last - first) / 2);
  std::vector<std::pair<int, int>> out;
  for (const auto& w : {std::pair{first, last}, std::pair{first + 1, last}, std::pair{first, last - 1},
                        std::pair{first, first + half}, std::pair{last - half, last}})
    if (w.second - w.first >= 2 && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
  return out;
}

}  // namespace

SpectrumAccumulator::SpectrumAccumulator(const AnalysisSetup& setup) : setup_(setup) {
  const double dk = 2 * M_PI / setup.box_length;
  const double lo = std::isnan(setup.options.fit_k_min) ? dk : setup.options.fit_k_min;
  fit_ = shells_in(dk, setup.shells, lo, setup.options.fit_k_max);
  if (fit_.size() < 3)
    throw UsageError(
        fmt::format("--fit-k-min/--fit-k-max: the fit range [{:g}, {:g}] holds {} shell(s) of width 2 pi "
                    "/ L = {:g}; it needs at least 3",
                    lo, setup.options.fit_k_max, fit_.size(), dk));
}

template <int D>
void SpectrumAccumulator::add_snapshot(const SnapshotView<D>& v) {
  const Snapshot<D>& s = v.snapshot;
  const ShellWavevectors<D> k = shell_wavevectors(s.box, setup_.shells);
  const auto power =
      setup_.options.direct_spectrum ? mode_power_direct(s, k) : mode_power_fast(s, k, setup_.options.nufft_tolerance);
  rows_.push_back(shell_sums(s, k, power));
}

void SpectrumAccumulator::merge_from(const SpectrumAccumulator& b) {
  rows_.insert(rows_.end(), b.rows_.begin(), b.rows_.end());
}

void SpectrumAccumulator::finish(const Accumulators&) {
  r_ = SpectrumResults{};
  if (rows_.empty()) return;
  const int d = setup_.dimension, shells = setup_.shells;
  const double dk = 2 * M_PI / setup_.box_length;
  SpectrumResults& r = r_;
  PooledShells pooled(d, dk, shells);
  for (const ShellSums& row : rows_) pooled.add(row);
  for (int m = 0; m < shells; ++m) {
    r.k.push_back((m + 1) * dk);
    r.k_mean.push_back(pooled.mean_k(m));
    r.k_count.push_back(std::int64_t(std::llround(pooled.count[m])));
    r.e.push_back(pooled.e(m));
    r.E.push_back(radial(d, r.k[m], r.e[m]));
  }
  const int first = fit_.front(), last = fit_.back();
  const auto exponent = [&](SpectrumEstimator how, int lo, int hi) {
    return jackknife_exponent(rows_, d, dk, how, lo, hi);
  };
  const ExponentFit primary = exponent(SpectrumEstimator::shell_average, first, last);
  const ExponentFit mean_k = exponent(SpectrumEstimator::shell_mean_k, first, last);
  const ExponentFit centre = exponent(SpectrumEstimator::shell_centre, first, last);
  r.beta = primary.beta;
  r.beta_stderr = primary.standard_error;
  r.beta_mean_k = mean_k.beta;
  r.beta_mean_k_stderr = mean_k.standard_error;
  r.beta_centre = centre.beta;
  r.beta_centre_stderr = centre.standard_error;
  r.beta_stderr_method = rows_.size() >= 2 ? fmt::format("block jackknife over {} blocks of consecutive snapshots",
                                                         std::min<std::size_t>(rows_.size(), 10))
                                           : std::string("none (one snapshot)");
  r.fit_shells = int(fit_.size());
  r.fit_k_min = r.k[first];
  r.fit_k_max = r.k[last];
  for (const auto& [lo, hi] : exponent_windows(first, last)) {
    const ExponentFit w = exponent(SpectrumEstimator::shell_average, lo, hi);
    r.window_k_min.push_back(r.k[lo]);
    r.window_k_max.push_back(r.k[hi]);
    r.window_shells.push_back(hi - lo + 1);
    r.window_beta.push_back(w.beta);
    r.window_beta_stderr.push_back(w.standard_error);
  }
  const std::vector<double> weights = shell_weights(rows_, pooled);
  for (int m = 1; m + 1 < shells; ++m) {
    r.local_k.push_back(r.k[m]);
    r.local_slope.push_back(spectrum_exponent(pooled, SpectrumEstimator::shell_average, m - 1, m + 1, weights));
  }
}

void SpectrumAccumulator::write(hid_t root) const {
  const SpectrumResults& r = r_;
  const AnalysisOptions& o = setup_.options;
  const io::h5::Group g = io::h5::create_group(root, "spectrum", true);
  write_vector(g, "k", r.k);
  write_vector(g, "k_mean", r.k_mean);
  io::h5::write_dataset<std::int64_t>(g, "wavevectors", {r.k_count.size()}, r.k_count);
  write_vector(g, "e", r.e);
  write_vector(g, "E", r.E);
  {
    const io::h5::Group w = io::h5::create_group(g, "windows", true);
    write_vector(w, "k_min", r.window_k_min);
    write_vector(w, "k_max", r.window_k_max);
    io::h5::write_dataset<std::int64_t>(w, "shells", {r.window_shells.size()}, r.window_shells);
    write_vector(w, "exponent", r.window_beta);
    write_vector(w, "exponent_stderr", r.window_beta_stderr);
    const io::h5::Group l = io::h5::create_group(g, "local_slope", true);
    write_vector(l, "k", r.local_k);
    write_vector(l, "slope", r.local_slope);
    io::h5::write_attribute(l, "definition",
                            std::string("primary estimator over shells m - 1, m, m + 1; k of shell m"));
  }
  std::vector<double> e_sum, q_sum, bin_q_sum;
  std::vector<std::int64_t> count, bin_count;
  for (const auto& row : rows_) {
    e_sum.insert(e_sum.end(), row.e_sum.begin(), row.e_sum.end());
    count.insert(count.end(), row.count.begin(), row.count.end());
    q_sum.insert(q_sum.end(), row.q_sum.begin(), row.q_sum.end());
    bin_count.insert(bin_count.end(), row.bin_count.begin(), row.bin_count.end());
    bin_q_sum.insert(bin_q_sum.end(), row.bin_q_sum.begin(), row.bin_q_sum.end());
  }
  const hsize_t s = rows_.size(), m = setup_.shells, bins = m * kShellBins;
  io::h5::write_dataset<double>(g, "shell_e_sum", {s, m}, e_sum);
  io::h5::write_dataset<std::int64_t>(g, "shell_count", {s, m}, count);
  io::h5::write_dataset<double>(g, "shell_q_sum", {s, m}, q_sum);
  io::h5::write_dataset<std::int64_t>(g, "shell_bin_count", {s, bins}, bin_count);
  io::h5::write_dataset<double>(g, "shell_bin_q_sum", {s, bins}, bin_q_sum);
  io::h5::write_attribute(g, "exponent", r.beta);
  io::h5::write_attribute(g, "exponent_stderr", r.beta_stderr);
  io::h5::write_attribute(g, "exponent_method", estimator_name(SpectrumEstimator::shell_average));
  io::h5::write_attribute(g, "exponent_stderr_method", r.beta_stderr_method);
  io::h5::write_attribute(g, "exponent_shell_mean_k", r.beta_mean_k);
  io::h5::write_attribute(g, "exponent_shell_mean_k_stderr", r.beta_mean_k_stderr);
  io::h5::write_attribute(g, "exponent_shell_centre", r.beta_centre);
  io::h5::write_attribute(g, "exponent_shell_centre_stderr", r.beta_centre_stderr);
  io::h5::write_attribute(g, "fit_k_min", r.fit_k_min);
  io::h5::write_attribute(g, "fit_k_max", r.fit_k_max);
  io::h5::write_attribute(g, "fit_shells", r.fit_shells);
  io::h5::write_attribute(g, "method",
                          std::string(o.direct_spectrum ? "direct sum" : "type-1 NUFFT (ES kernel, FFTW)"));
  io::h5::write_attribute(g, "nufft_tolerance", o.nufft_tolerance);
  io::h5::write_attribute(g, "E_definition", std::string(setup_.dimension == 3 ? "4 pi k^2 e(k)" : "2 pi k e(k)"));
}

void SpectrumAccumulator::summarise(nlohmann::json& j) const {
  const SpectrumResults& r = r_;
  j["spectrum_exponent"] = json_number(r.beta);
  j["spectrum_exponent_stderr"] = json_number(r.beta_stderr);
  j["spectrum_exponent_shell_mean_k"] = json_number(r.beta_mean_k);
  j["spectrum_exponent_shell_mean_k_stderr"] = json_number(r.beta_mean_k_stderr);
  j["spectrum_exponent_shell_centre"] = json_number(r.beta_centre);
  j["spectrum_exponent_shell_centre_stderr"] = json_number(r.beta_centre_stderr);
  j["spectrum_fit_k_min"] = json_number(r.fit_k_min);
  j["spectrum_fit_k_max"] = json_number(r.fit_k_max);
  nlohmann::json windows = nlohmann::json::array();
  for (std::size_t w = 0; w < r.window_beta.size(); ++w)
    windows.push_back({{"k_min", r.window_k_min[w]},
                       {"k_max", r.window_k_max[w]},
                       {"shells", r.window_shells[w]},
                       {"exponent", json_number(r.window_beta[w])},
                       {"exponent_stderr", json_number(r.window_beta_stderr[w])}});
  j["spectrum_windows"] = windows;
}

std::vector<TableRow> SpectrumAccumulator::table() const {
  const SpectrumResults& r = r_;
  return {{fmt::format("E(k) exponent beta, k in [{:.3g}, {:.3g}]", r.fit_k_min, r.fit_k_max), r.beta, r.beta_stderr},
          {"  beta placed at shell mean |k|", r.beta_mean_k, r.beta_mean_k_stderr},
          {"  beta placed at shell centres", r.beta_centre, r.beta_centre_stderr}};
}

}  // namespace granflow::analysis

namespace granflow::analysis {
template void SpectrumAccumulator::add_snapshot<2>(const SnapshotView<2>&);
template void SpectrumAccumulator::add_snapshot<3>(const SnapshotView<3>&);
}  // namespace granflow::analysis
