// Times each part of the analysis on one random N = 65536 3D snapshot
// (phi = 0.66 box, Gaussian field): spectrum fast path and direct sum (the
// direct sum on the fit shells, its cost per wavevector extrapolated to all
// shells), C_pair to L/2, coarse-grained vorticity, clusters; and ("run")
// the whole analysis (class Analysis, default options) of 20 such
// snapshots, against the MD time that makes 20 frames at the measured MD
// throughput of this machine (RESULTS.md: 2.813e7 atom-steps/s, N = 65536,
// phi = 0.66, 2 threads), expressed as MD steps per frame.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <random>
#include <set>
#include <string>

#include "analysis/clusters.hpp"
#include "analysis/coarse_grain.hpp"
#include "analysis/correlation.hpp"
#include "analysis/options.hpp"
#include "analysis/pipeline.hpp"
#include "analysis/spectrum.hpp"

using namespace granflow;
using namespace granflow::analysis;

template <class F>
double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Median over `reps` runs of f (BENCH_REPS, default 1): on a shared
// machine one run is at the mercy of the load.
template <class F>
double median_seconds(int reps, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) t.push_back(seconds(f));
  std::sort(t.begin(), t.end());
  return reps % 2 ? t[reps / 2] : 0.5 * (t[reps / 2 - 1] + t[reps / 2]);
}

// Arguments: the parts to time (spectrum, direct, pair, vorticity, clusters, run); all by default.
int main(int argc, char** argv) {
  std::set<std::string> parts{"spectrum", "direct", "pair", "vorticity", "clusters", "run"};
  if (argc > 1) parts = std::set<std::string>(argv + 1, argv + argc);
  const auto want = [&](const char* p) { return parts.count(p) > 0; };
  const std::size_t n = 65536;
  const double v = 0.5 * (4.0 / 3 * M_PI) * (0.125 + 0.343);  // mean particle volume
  const double L = std::cbrt(n * v / 0.66);
  Snapshot<3> s;
  s.box.L = L;
  s.box.offset = 0.3 * L;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  for (std::size_t i = 0; i < n; ++i) {
    Vec<3> r;
    for (int m = 0; m < 3; ++m) r += s.box.lattice_vector(m) * u(rng);
    s.position.push_back(s.box.wrap(r));
    s.field.push_back(Vec<3>{{g(rng), g(rng), g(rng)}});
    s.radius.push_back(i % 2 ? 0.7 : 0.5);
  }
  fmt::print("N = {}, L = {:.3f}, threads = {}\n", n, L, omp_get_max_threads());
  const auto k_all = shell_wavevectors(s.box, shell_count(2 * M_PI / kMeanDiameter, L));
  const auto k_fit = shell_wavevectors(s.box, shell_count(2 * M_PI / (3 * kMeanDiameter), L));
  std::vector<double> p;
  const double nan = std::nan("");
  double t_fast = nan, t_direct_fit = nan, t_pair = nan, t_cg = nan, t_cl = nan;
  const double tolerance = AnalysisOptions{}.nufft_tolerance;
  const char* reps_env = std::getenv("BENCH_REPS");
  const int reps = std::max(1, reps_env ? std::atoi(reps_env) : 1);
  if (reps > 1) fmt::print("median of {} runs per part\n", reps);
  if (want("spectrum")) t_fast = median_seconds(reps, [&] { p = mode_power_fast(s, k_all, tolerance); });
  if (want("direct")) t_direct_fit = median_seconds(reps, [&] { p = mode_power_direct(s, k_fit); });
  const double t_direct_all = t_direct_fit * double(k_all.n.size()) / double(k_fit.n.size());
  if (want("pair")) t_pair = median_seconds(reps, [&] { pair_sums(s, L / 2, 0.05); });
  CoarseFields<3> cg;
  if (want("vorticity") || want("clusters"))
    t_cg = median_seconds(reps, [&] { cg = coarse_grain(s, kMeanDiameter, 3 * kMeanDiameter); });
  if (want("clusters")) t_cl = median_seconds(reps, [&] { vortex_clusters(s, cg.omega, M_PI / 6); });
  fmt::print("| part | seconds |\n|---|---|\n");
  fmt::print("| spectrum, fast path (NUFFT, tolerance {:g}, {} wavevectors to 2 pi/d_m) | {:.3f} |\n", tolerance,
             k_all.n.size(), t_fast);
  fmt::print("| spectrum, direct sum on the {} fit-range wavevectors | {:.3f} |\n", k_fit.n.size(), t_direct_fit);
  fmt::print("| spectrum, direct sum to 2 pi/d_m (extrapolated per wavevector) | {:.1f} |\n", t_direct_all);
  fmt::print("| fast-path speed-up over the direct sum (to 2 pi/d_m) | {:.0f}x |\n", t_direct_all / t_fast);
  fmt::print("| C_pair to L/2 | {:.3f} |\n", t_pair);
  fmt::print("| coarse-grained vorticity (cut 3 d_m) | {:.3f} |\n", t_cg);
  fmt::print("| clusters (contacts, union-find, psi) | {:.3f} |\n", t_cl);
  if (!want("run")) return 0;
  // A run of 20 frames: the same box at 20 strains (offsets), fresh
  // positions and fields per frame.
  const int frames = 20;
  Pipeline analysis(AnalysisOptions{}, 3, L, std::int64_t(n));
  double t_run = 0;
  for (int f = 0; f < frames; ++f) {
    Snapshot<3> frame = s;
    frame.box.offset = std::fmod(0.05 * f, 1.0) * L;
    frame.position.clear();
    for (std::size_t i = 0; i < n; ++i) {
      Vec<3> r;
      for (int m = 0; m < 3; ++m) r += frame.box.lattice_vector(m) * u(rng);
      frame.position.push_back(frame.box.wrap(r));
      frame.field[i] = Vec<3>{{g(rng), g(rng), g(rng)}};
    }
    SnapshotRecord record;
    record.frame = f;
    record.strain = 0.05 * f;
    record.offset = frame.box.offset;
    t_run += seconds([&] { analysis.add(frame, record); });
  }
  t_run += seconds([&] { analysis.finish(); });
  const auto tm = [&](const char* part) { return analysis.seconds(part) / frames; };
  const double md_rate = 2.813e7;  // atom-steps/s, RESULTS.md (N = 65536, phi = 0.66, 2 threads)
  const double steps = t_run / frames * md_rate / double(n);  // MD steps that cost one frame's analysis
  fmt::print("| whole analysis of {} frames (all parts, pooled results) | {:.2f} |\n", frames, t_run);
  fmt::print(
      "| per frame: spectrum {:.3f}, correlation {:.3f}, vorticity {:.3f}, clusters {:.3f}, pdf {:.3f} | {:.3f} |\n",
      tm("spectrum"), tm("correlation"), tm("vorticity"), tm("clusters"), tm("pdf"), t_run / frames);
  fmt::print("| MD steps of N = {} at {:.3g} atom-steps/s that cost as much as one frame's analysis | {:.0f} |\n", n,
             md_rate, steps);
}
