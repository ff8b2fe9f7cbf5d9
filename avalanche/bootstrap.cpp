#include "avalanche/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granflow::avalanche {

std::vector<double> common_edges(const std::vector<SizeRuns>& sizes, int bins_per_decade) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto& s : sizes)
    for (const auto& run : s.runs)
      for (double v : run)
        if (v > 0) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
  if (!(hi > 0)) return {};
  return log_bin_edges(lo, hi, bins_per_decade);
}

std::vector<SizeCurve> fit_curves(const std::vector<SizeRuns>& sizes, const std::vector<double>& edges,
                                  const FitSettings& settings) {
  std::vector<SizeCurve> curves;
  if (edges.empty()) return curves;
  for (const auto& s : sizes) {
    std::vector<double> all;
    for (const auto& run : s.runs) all.insert(all.end(), run.begin(), run.end());
    SizeCurve c;
    c.box_length = s.box_length;
    const Density d = log_binned_density(all, edges, settings.min_count);
    for (std::size_t i = 0; i < d.size.size(); ++i) {
      if (d.size[i] < settings.fit_min_size) continue;
      c.density.size.push_back(d.size[i]);
      c.density.density.push_back(d.density[i]);
      c.density.error.push_back(d.error[i]);
      c.density.count.push_back(d.count[i]);
    }
    curves.push_back(std::move(c));
  }
  return curves;
}

std::vector<std::size_t> strain_blocks(const std::vector<double>& strain, double start, double end, std::size_t count) {
  std::vector<std::size_t> out;
  const double width = (end - start) / static_cast<double>(std::max<std::size_t>(count, 1));
  for (double s : strain) {
    const double k = width > 0 ? std::floor((s - start) / width) : 0.0;
    out.push_back(
        static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(std::max<std::size_t>(count, 1) - 1))));
  }
  return out;
}

namespace {

// One drawn run: its events i.i.d., or its blocks with replacement.
std::vector<double> resample_run(const SizeRuns& s, std::size_t k, std::mt19937_64& rng) {
  const auto& run = s.runs[k];
  std::vector<double> drawn;
  if (run.empty()) return drawn;
  if (s.block.empty()) {
    std::uniform_int_distribution<std::size_t> pick_event(0, run.size() - 1);
    drawn.reserve(run.size());
    for (std::size_t e = 0; e < run.size(); ++e) drawn.push_back(run[pick_event(rng)]);
    return drawn;
  }
  const std::size_t count = std::max<std::size_t>(s.blocks[k], 1);
  std::vector<std::vector<double>> by_block(count);
  for (std::size_t e = 0; e < run.size(); ++e) by_block[std::min(s.block[k][e], count - 1)].push_back(run[e]);
  std::uniform_int_distribution<std::size_t> pick_block(0, count - 1);
  for (std::size_t b = 0; b < count; ++b) {
    const auto& block = by_block[pick_block(rng)];
    drawn.insert(drawn.end(), block.begin(), block.end());
  }
  return drawn;
}

}  // namespace

std::vector<SizeRuns> resample(const std::vector<SizeRuns>& sizes, std::mt19937_64& rng) {
  std::vector<SizeRuns> out;
  for (const auto& s : sizes) {
    SizeRuns r;
    r.box_length = s.box_length;
    if (!s.runs.empty()) {
      std::uniform_int_distribution<std::size_t> pick_run(0, s.runs.size() - 1);
      for (std::size_t k = 0; k < s.runs.size(); ++k) r.runs.push_back(resample_run(s, pick_run(rng), rng));
    }
    out.push_back(std::move(r));
  }
  return out;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= values.size()) return values.back();
  return values[i] + (pos - static_cast<double>(i)) * (values[i + 1] - values[i]);
}

BootstrapResult bootstrap_collapse(const std::vector<SizeRuns>& sizes, const std::vector<double>& edges,
                                   const FitSettings& settings, int replicates, std::uint64_t seed, double confidence,
                                   std::optional<Start> start) {
  if (!(confidence > 0 && confidence < 1)) throw std::invalid_argument("confidence must be in (0, 1)");
  BootstrapResult r;
  std::mt19937_64 rng(seed);
  for (int b = 0; b < replicates; ++b) {
    FitStarts starts{7, {}};
    if (start) starts.points.push_back(*start);
    const auto fit = fit_collapse(fit_curves(resample(sizes, rng), edges, settings), settings.bounds, starts);
    if (!fit) {
      ++r.failures;
      continue;
    }
    r.tau.push_back(fit->tau);
    r.d_f.push_back(fit->d_f);
  }
  const double tail = (1 - confidence) / 2;
  r.tau_low = quantile(r.tau, tail);
  r.tau_high = quantile(r.tau, 1 - tail);
  r.d_f_low = quantile(r.d_f, tail);
  r.d_f_high = quantile(r.d_f, 1 - tail);
  return r;
}

}  // namespace granflow::avalanche
