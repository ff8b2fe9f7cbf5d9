#include "analysis/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include "analysis/coarse_grain.hpp"
#include "analysis/spectrum_fit.hpp"
#include "config/config.hpp"

namespace granflow::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void require(bool ok, const std::string& message) {
  if (!ok) throw ConfigError(message);
}

// Shell spectrum -> E(k): the shell's surface times e.
double radial(int d, double k, double e) { return d == 3 ? 4 * M_PI * k * k * e : 2 * M_PI * k * e; }

}  // namespace

Analysis::Analysis(const AnalysisOptions& o, int dimension, double box_length, std::int64_t particles,
                   double mean_diameter)
    : options_(o), d_(dimension), L_(box_length), n_(particles), d_m_(mean_diameter) {
  require(o.theta_c > 0 && o.theta_c < M_PI, fmt::format("--theta-c must be in (0, pi), got {:g}", o.theta_c));
  require(o.dr > 0, fmt::format("--dr must be positive, got {:g}", o.dr));
  require(o.cg_width > 0 && o.cg_cut > 0, fmt::format("--cg-cut must be positive, got {:g}", o.cg_cut));
  require(o.k_max > 0, fmt::format("--k-max must be positive, got {:g}", o.k_max));
  require(o.nufft_tolerance >= 1e-15 && o.nufft_tolerance < 1e-2,
          fmt::format("--nufft-tolerance must be in [1e-15, 1e-2), got {:g}", o.nufft_tolerance));
  require(o.pdf_bins >= 2, "the PDF needs at least 2 bins");
  require(o.cluster_min_size >= 0, "--cluster-min-size must be >= 0 (0: chosen by the Kolmogorov-Smirnov distance)");
  require(o.cluster_bootstrap >= 0, "--cluster-bootstrap must be >= 0");
  r_max_ = std::isnan(o.r_max) ? L_ / 2 : o.r_max;
  require(r_max_ > 0 && r_max_ <= L_, fmt::format("--r-max must be in (0, L = {:g}], got {:g}", L_, r_max_));
  constexpr double kMaxBins = 1e7;  // C(r) bins: beyond this --dr is a typo, not a resolution
  require(r_max_ / o.dr <= kMaxBins,
          fmt::format("--dr {:g} gives {:.3g} bins of C(r) up to r = {:g}; use at most {:g}", o.dr, r_max_ / o.dr,
                      r_max_, kMaxBins));
  require(o.cg_cut <= L_, fmt::format("--cg-cut {:g} exceeds the box length L = {:g}", o.cg_cut, L_));
  shells_ = shell_count(std::max(o.k_max, o.fit_k_max), L_);
  require(shells_ >= 1, fmt::format("--k-max {:g} is below the first shell 2 pi / L = {:g}", o.k_max, 2 * M_PI / L_));
  if (o.wants("spectrum")) {
    const auto fit = fit_shells();
    require(fit.size() >= 3,
            fmt::format("--fit-k-min/--fit-k-max: the fit range [{:g}, {:g}] holds {} shell(s) of width 2 pi / L = "
                        "{:g}; it needs at least 3",
                        fit_k_min(), o.fit_k_max, fit.size(), 2 * M_PI / L_));
  }
  const int components = d_, omega_components = d_ == 3 ? 3 : 1;
  du_values_.resize(components);
  omega_values_.resize(omega_components);
  size_count_.assign(n_ + 1, 0);
  psi_sum_.assign(n_ + 1, 0.0);
}

double Analysis::fit_k_min() const { return std::isnan(options_.fit_k_min) ? 2 * M_PI / L_ : options_.fit_k_min; }

std::vector<int> Analysis::fit_shells() const {
  const double dk = 2 * M_PI / L_, lo = fit_k_min(), hi = options_.fit_k_max;
  std::vector<int> m;
  for (int s = 1; s <= shells_; ++s)
    if (s * dk >= lo * (1 - 1e-9) && s * dk <= hi * (1 + 1e-9)) m.push_back(s - 1);
  return m;
}

template <int D>
void Analysis::add(const Snapshot<D>& s, const SnapshotRecord& record) {
  if (D != d_ || std::int64_t(s.size()) != n_ || s.box.L != L_)
    throw std::invalid_argument("Analysis::add: the snapshot's dimension, N or L differs from the analysis'");
  using clock = std::chrono::steady_clock;
  const AnalysisOptions& o = options_;
  records_.push_back(record);
  if (o.wants("spectrum")) {
    const auto t0 = clock::now();
    const ShellWavevectors<D> k = shell_wavevectors(s.box, shells_);
    const auto power = o.direct_spectrum ? mode_power_direct(s, k) : mode_power_fast(s, k, o.nufft_tolerance);
    shell_rows_.push_back(shell_sums(s, k, power));
    timings_.spectrum += seconds_since(t0);
  }
  if (o.wants("correlation")) {
    const auto t0 = clock::now();
    pair_rows_.push_back(pair_sums(s, r_max_, o.dr));
    timings_.correlation += seconds_since(t0);
  }
  const bool need_fields = o.wants("vorticity") || o.wants("clusters") || o.wants("pdf") || o.keep_fields;
  if (!need_fields) return;
  auto t0 = clock::now();
  const CoarseFields<D> cg = coarse_grain(s, o.cg_width, o.cg_cut);
  timings_.vorticity += seconds_since(t0);
  constexpr int W = kOmegaComponents<D>;
  if (o.wants("pdf")) {
    t0 = clock::now();
    std::vector<PowerSums> du(D), om(W);
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (int a = 0; a < D; ++a) {
        du_values_[a].push_back(s.field[i][a]);
        du[a].add(s.field[i][a]);
      }
      for (int a = 0; a < W; ++a) {
        omega_values_[a].push_back(cg.omega[i * W + a]);
        om[a].add(cg.omega[i * W + a]);
      }
    }
    du_moments_.push_back(du);
    omega_moments_.push_back(om);
    timings_.pdf += seconds_since(t0);
  }
  Clusters cl;
  if (o.wants("clusters") || o.keep_fields) {
    t0 = clock::now();
    cl = vortex_clusters(s, cg.omega, o.theta_c);
    const double psi_c = std::cos(o.theta_c);
    std::map<std::int64_t, std::int64_t> sizes;
    for (std::size_t c = 0; c < cl.size.size(); ++c) ++sizes[cl.size[c]];
    snapshot_sizes_.emplace_back(sizes.begin(), sizes.end());
    for (std::size_t c = 0; c < cl.size.size(); ++c) {
      ++size_count_[cl.size[c]];
      psi_sum_[cl.size[c]] += cl.psi[c];
      if (cl.size[c] >= 2) {
        ++clusters_2plus_;
        multiaxial_ += cl.psi[c] < psi_c;
      }
    }
    timings_.clusters += seconds_since(t0);
  }
  if (o.keep_fields) {
    KeptFields f;
    f.rho = cg.rho;
    for (const auto& v : cg.du)
      for (int a = 0; a < D; ++a) f.du.push_back(v[a]);
    f.omega = cg.omega;
    f.label = cl.label;
    kept_.push_back(std::move(f));
  }
}

void Analysis::merge(const Analysis& b) {
  if (b.d_ != d_ || b.L_ != L_ || b.n_ != n_)
    throw std::invalid_argument("Analysis::merge: the analyses differ in dimension, N or L");
  records_.insert(records_.end(), b.records_.begin(), b.records_.end());
  shell_rows_.insert(shell_rows_.end(), b.shell_rows_.begin(), b.shell_rows_.end());
  pair_rows_.insert(pair_rows_.end(), b.pair_rows_.begin(), b.pair_rows_.end());
  for (std::size_t a = 0; a < du_values_.size(); ++a)
    du_values_[a].insert(du_values_[a].end(), b.du_values_[a].begin(), b.du_values_[a].end());
  for (std::size_t a = 0; a < omega_values_.size(); ++a)
    omega_values_[a].insert(omega_values_[a].end(), b.omega_values_[a].begin(), b.omega_values_[a].end());
  du_moments_.insert(du_moments_.end(), b.du_moments_.begin(), b.du_moments_.end());
  omega_moments_.insert(omega_moments_.end(), b.omega_moments_.begin(), b.omega_moments_.end());
  for (std::size_t c = 0; c < size_count_.size(); ++c) {
    size_count_[c] += b.size_count_[c];
    psi_sum_[c] += b.psi_sum_[c];
  }
  snapshot_sizes_.insert(snapshot_sizes_.end(), b.snapshot_sizes_.begin(), b.snapshot_sizes_.end());
  multiaxial_ += b.multiaxial_;
  clusters_2plus_ += b.clusters_2plus_;
  kept_.insert(kept_.end(), b.kept_.begin(), b.kept_.end());
  timings_.spectrum += b.timings_.spectrum;
  timings_.correlation += b.timings_.correlation;
  timings_.vorticity += b.timings_.vorticity;
  timings_.clusters += b.timings_.clusters;
  timings_.pdf += b.timings_.pdf;
}

Results Analysis::results() const {
  Results r;
  const AnalysisOptions& o = options_;
  if (o.wants("spectrum") && !shell_rows_.empty()) spectrum_results(r);
  if (o.wants("correlation") && !pair_rows_.empty()) {
    PairSums pooled;
    for (const PairSums& p : pair_rows_) pooled.add(p);
    for (std::size_t b = 0; b < pooled.count.size(); ++b) r.r.push_back((b + 0.5) * o.dr);
    r.c_pair = pair_correlation(pooled);
    r.c_pair_stderr = pair_correlation_stderr(pooled);
    const double rho = double(n_) / std::pow(L_, d_);
    r.c = density_weighted_correlation(pooled, d_, rho, o.dr);
    r.c_stderr = density_weighted_correlation_stderr(pooled, d_, rho, o.dr);
    const double hi = std::isnan(o.xi_r_max) ? r_max_ : o.xi_r_max;
    r.xi = fit_weighted_exponential_tail(r.r, r.c, r.c_stderr, o.xi_r_min, hi);
    r.xi_pair = fit_exponential_tail(r.r, r.c_pair, o.xi_r_min, hi);
    if (!r.e.empty()) {
      ShellPower power;
      const double snapshots = double(shell_rows_.size());
      power.particles = double(n_);
      power.volume = std::pow(L_, d_);
      power.mean_u2 = pooled.u2_sum / double(pooled.particles);
      for (std::size_t m = 0; m < r.e.size(); ++m) {
        power.k.push_back(r.k_mean[m]);
        power.mode_power.push_back(2 * r.e[m] / rho);  // e = (rho / 2) |du_hat|^2
        power.modes.push_back(double(r.k_count[m]) / snapshots);
      }
      r.c_field = field_correlation(d_, power, r.r);
      r.xi_field = fit_exponential_tail(r.r, r.c_field, o.xi_r_min, hi);
    } else {
      r.xi_field = {kNaN, kNaN, 0};
    }
  } else {
    r.xi = r.xi_pair = r.xi_field = {kNaN, kNaN, 0};
  }
  if (o.wants("pdf")) {
    for (const auto& v : du_values_) r.du_pdf.push_back(make_pdf(v, o.pdf_bins));
    for (const auto& v : omega_values_) r.omega_pdf.push_back(make_pdf(v, o.pdf_bins));
  }
  if (o.wants("clusters")) {
    // Log bins on the integers: edges grow by 10^(1/10), at least by one.
    std::vector<std::int64_t> edges{1};
    while (edges.back() <= n_) edges.push_back(std::max(edges.back() + 1, std::int64_t(std::ceil(edges.back() * 1.2589254))));
    std::int64_t total = 0;
    double size_sum = 0;
    for (std::int64_t s = 1; s <= n_; ++s) {
      total += size_count_[s];
      size_sum += double(s) * double(size_count_[s]);
    }
    r.cluster_count = total;
    r.mean_cluster_size = total ? size_sum / double(total) : kNaN;
    for (std::size_t j = 0; j + 1 < edges.size(); ++j) {
      std::int64_t c = 0;
      double psi = 0;
      for (std::int64_t s = edges[j]; s < edges[j + 1] && s <= n_; ++s) {
        c += size_count_[s];
        psi += psi_sum_[s];
      }
      r.size_edges.push_back(double(edges[j]));
      r.size_centre.push_back(std::sqrt(double(edges[j]) * double(edges[j + 1] - 1)));
      r.size_pdf.push_back(total ? double(c) / (double(total) * double(edges[j + 1] - edges[j])) : kNaN);
      r.psi_of_size.push_back(c ? psi / double(c) : kNaN);
    }
    r.size_edges.push_back(double(edges.back()));
    r.clusters = fit_cluster_sizes(size_count_, n_, o.cluster_min_size, snapshot_sizes_, o.cluster_bootstrap);
    r.cluster_fit = r.clusters.fit;
    r.xi_c = std::pow(r.cluster_fit.nu, 1.0 / d_);
    r.multiaxial_fraction = clusters_2plus_ ? double(multiaxial_) / double(clusters_2plus_) : kNaN;
  } else {
    r.cluster_fit.alpha = r.cluster_fit.nu = r.cluster_fit.alpha_stderr = r.cluster_fit.nu_stderr = kNaN;
    r.xi_c = r.multiaxial_fraction = kNaN;
  }
  return r;
}

namespace {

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

void Analysis::spectrum_results(Results& r) const {
  const double dk = 2 * M_PI / L_;
  PooledShells pooled(d_, dk, shells_);
  for (const ShellSums& row : shell_rows_) pooled.add(row);
  for (int m = 0; m < shells_; ++m) {
    r.k.push_back((m + 1) * dk);
    r.k_mean.push_back(pooled.mean_k(m));
    r.k_count.push_back(std::int64_t(std::llround(pooled.count[m])));
    r.e.push_back(pooled.e(m));
    r.E.push_back(radial(d_, r.k[m], r.e[m]));
  }
  const auto fit = fit_shells();
  const int first = fit.front(), last = fit.back();
  const auto exponent = [&](SpectrumEstimator how, int lo, int hi) {
    return jackknife_exponent(shell_rows_, d_, dk, how, lo, hi);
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
  r.beta_stderr_method = shell_rows_.size() >= 2
                             ? fmt::format("block jackknife over {} blocks of consecutive snapshots",
                                           std::min<std::size_t>(shell_rows_.size(), 10))
                             : std::string("none (one snapshot)");
  r.fit_shells = int(fit.size());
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
  const std::vector<double> weights = shell_weights(shell_rows_, pooled);
  for (int m = 1; m + 1 < shells_; ++m) {
    r.local_k.push_back(r.k[m]);
    r.local_slope.push_back(spectrum_exponent(pooled, SpectrumEstimator::shell_average, m - 1, m + 1, weights));
  }
}

template void Analysis::add<2>(const Snapshot<2>&, const SnapshotRecord&);
template void Analysis::add<3>(const Snapshot<3>&, const SnapshotRecord&);

}  // namespace granflow::analysis
