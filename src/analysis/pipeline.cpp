#include "analysis/pipeline.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "analysis/accumulators.hpp"
#include "analysis/spectrum.hpp"
#include "errors.hpp"

namespace granflow::analysis {

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw UsageError(message);
}

// The checks that need the box; check_options holds the others.
AnalysisSetup checked_setup(const AnalysisOptions& o, int d, double L, std::int64_t n, double d_m) {
  check_options(o);
  AnalysisSetup s{o, d, L, n, d_m, 0, 0};
  s.r_max = std::isnan(o.r_max) ? L / 2 : o.r_max;
  require(s.r_max > 0 && s.r_max <= L, fmt::format("--r-max must be in (0, L = {:g}], got {:g}", L, s.r_max));
  constexpr double kMaxBins = 1e7;  // C(r) bins: beyond this --dr is a typo, not a resolution
  require(s.r_max / o.dr <= kMaxBins,
          fmt::format("--dr {:g} gives {:.3g} bins of C(r) up to r = {:g}; use at most {:g}", o.dr, s.r_max / o.dr,
                      s.r_max, kMaxBins));
  require(o.cg_cut <= L, fmt::format("--cg-cut {:g} exceeds the box length L = {:g}", o.cg_cut, L));
  s.shells = shell_count(std::max(o.k_max, o.fit_k_max), L);
  require(s.shells >= 1, fmt::format("--k-max {:g} is below the first shell 2 pi / L = {:g}", o.k_max, 2 * M_PI / L));
  return s;
}

// Runs f and adds its wall time to `total`.
template <class F>
void timed(double& total, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Pipeline::Pipeline(const AnalysisOptions& o, int dimension, double box_length, std::int64_t particles,
                   double mean_diameter)
    : setup_(checked_setup(o, dimension, box_length, particles, mean_diameter)), list_(make_accumulators(setup_)) {
  for (const auto& a : list_) {
    need_fields_ = need_fields_ || a->needs_fields();
    need_clusters_ = need_clusters_ || a->needs_clusters();
  }
}

template <int D>
void Pipeline::add(const Snapshot<D>& s, const SnapshotRecord& record) {
  if (D != setup_.dimension || std::int64_t(s.size()) != setup_.particles || s.box.L != setup_.box_length)
    throw std::invalid_argument("Pipeline::add: the snapshot's dimension, N or L differs from the pipeline's");
  records_.push_back(record);
  std::optional<CoarseFields<D>> fields;
  std::optional<Clusters> clusters;
  if (need_fields_)
    timed(seconds_["vorticity"], [&] { fields = coarse_grain(s, setup_.options.cg_width, setup_.options.cg_cut); });
  if (need_clusters_)
    timed(seconds_["clusters"], [&] { clusters = vortex_clusters(s, fields->omega, setup_.options.theta_c); });
  const SnapshotView<D> view{s, fields ? &*fields : nullptr, clusters ? &*clusters : nullptr};
  for (const auto& a : list_) {
    double ignored = 0;
    const std::string name = a->timing_name();
    timed(name.empty() ? ignored : seconds_[name], [&] { a->add(view); });
  }
}

void Pipeline::merge(const Pipeline& b) {
  const AnalysisSetup& s = setup_;
  if (b.setup_.dimension != s.dimension || b.setup_.box_length != s.box_length || b.setup_.particles != s.particles ||
      b.list_.size() != list_.size())
    throw std::invalid_argument("Pipeline::merge: the pipelines differ in dimension, N, L or analyses");
  records_.insert(records_.end(), b.records_.begin(), b.records_.end());
  for (std::size_t i = 0; i < list_.size(); ++i) list_[i]->merge(*b.list_[i]);
  for (const auto& [name, t] : b.seconds_) seconds_[name] += t;
}

void Pipeline::finish() {
  Accumulators done;  // the finished ones, borrowed for the next in order
  for (auto& a : list_) {
    a->finish(done);
    done.push_back(std::move(a));
  }
  list_ = std::move(done);
}

double Pipeline::seconds(const std::string& timing) const {
  const auto it = seconds_.find(timing);
  return it == seconds_.end() ? 0.0 : it->second;
}

template void Pipeline::add<2>(const Snapshot<2>&, const SnapshotRecord&);
template void Pipeline::add<3>(const Snapshot<3>&, const SnapshotRecord&);

}  // namespace granflow::analysis
