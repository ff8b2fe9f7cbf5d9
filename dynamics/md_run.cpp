#include "dynamics/md_run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "config/config.hpp"
#include "dynamics/md_setup.hpp"
#include "dynamics/md_system.hpp"
#include "dynamics/progress.hpp"
#include "io/checkpoint.hpp"
#include "io/initial_state.hpp"
#include "io/io_error.hpp"
#include "io/run_file.hpp"
#include "packing.hpp"
#include "provenance.hpp"
#include "statistics.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The one piece of global state: set by the signal handler, read by the loop.
std::atomic<int> g_stop_signal{0};
extern "C" void request_stop(int signal) { g_stop_signal = signal; }

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Context {
  const MdRunOptions& options;
  Config config;
  MdSetup setup;
  std::string config_toml;
  fs::path checkpoint;
  std::optional<Checkpoint> resume_from;
  std::optional<InitialState> initial;  // from a file
};

// A signal during the initial relaxation: nothing has been written yet.
struct Interrupted {};

struct RunStats {
  std::int64_t particles = 0, steps_run = 0;
  double wall_seconds = 0, volume_fraction = 0;
  std::int64_t builds = 0;
  std::size_t engine_bytes = 0;  // particle arrays + cell/pair lists + force work arrays
  int exit_code = 0;
};

void log_line(const Context& ctx, const std::string& text) {
  if (!ctx.options.quiet) fmt::print(stderr, "{}\n", text);
}

// Refuses outputs that would be overwritten, and a resume of another config.
void check_outputs(Context& ctx) {
  const auto& o = ctx.options;
  const fs::path parent = fs::absolute(o.output).parent_path();
  if (!fs::is_directory(parent))
    throw IoError(fmt::format("cannot create '{}': directory '{}' does not exist", o.output.string(), parent.string()));
  if (o.resume) {
    if (!fs::exists(ctx.checkpoint))
      throw IoError(fmt::format("--resume: no checkpoint '{}' next to '{}'", ctx.checkpoint.string(), o.output.string()));
    if (!fs::exists(o.output))
      throw IoError(fmt::format("--resume: run file '{}' is missing (its checkpoint exists)", o.output.string()));
    ctx.resume_from = read_checkpoint(ctx.checkpoint);
    const Config stored = config_from_toml(ctx.resume_from->config_toml, ctx.checkpoint.string());
    std::vector<std::string> diff;
    for (auto& k : differing_keys(stored, ctx.config))
      if (k != "output.checkpoint_every") diff.push_back(k);
    if (!diff.empty())
      throw ConfigError(fmt::format("--resume: '{}' was made by another config (differs in {}); use its config or a new -o",
                                    o.output.string(), fmt::join(diff, ", ")));
    return;
  }
  if (o.overwrite) return;
  for (const fs::path& p : {o.output, ctx.checkpoint, o.summary_json})
    if (!p.empty() && fs::exists(p))
      throw IoError(fmt::format("'{}' exists; pass --overwrite to replace it or --resume to continue the run", p.string()));
}

template <int D>
Particles<D> particles_from(const InitialState& s) {
  Particles<D> p;
  const std::size_t n = s.radius.size();
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.tag[i] = std::int64_t(i);
    p.radius[i] = s.radius[i];
    p.species[i] = s.species[i];
    for (int a = 0; a < D; ++a) {
      p.position[i][a] = s.position[i * D + a];
      p.velocity[i][a] = s.velocity[i * D + a];
    }
  }
  return p;
}

// Random mixture relaxed by the dissipative dynamics at zero strain.
template <int D>
MdSystem<D> relaxed_random_start(const Context& ctx) {
  const auto& sc = ctx.config.system;
  Box<D> box{box_length_for<D>(sc.particles, sc.size_ratio, sc.volume_fraction), 0.0};
  MdParameters par = ctx.setup.parameters(ctx.config.md.skin);
  par.gammadot = 0;
  MdSystem<D> sys(random_mixture<D>(sc.particles, sc.size_ratio, box, sc.seed), box, par);
  sys.start();
  const auto& pk = ctx.config.packing;
  Progress progress("relax", pk.relax_max_steps, sc.particles, ctx.options.quiet);
  double k_per_particle = 0;
  while (sys.step() < pk.relax_max_steps && !g_stop_signal) {
    sys.advance(false);
    if (sys.step() % 100 == 0) {
      k_per_particle = kinetic_energy(sys.particles()) / double(sc.particles);
      if (!std::isfinite(k_per_particle))
        throw NonFiniteError(fmt::format("the initial relaxation went non-finite at step {}", sys.step()));
      if (k_per_particle < pk.relax_kinetic_energy) break;
      progress.update(sys.step(), 0.0);
    }
  }
  progress.finish();
  if (g_stop_signal) throw Interrupted{};
  log_line(ctx, fmt::format("relaxed the random start in {} steps: K/N = {:.3g}{}", sys.step(), k_per_particle,
                            k_per_particle < pk.relax_kinetic_energy ? "" : " (packing.relax_max_steps reached)"));
  sys.set_gammadot(ctx.setup.gammadot);
  sys.reset_clock();
  sys.start();
  return sys;
}

template <int D>
MdSystem<D> initial_system(const Context& ctx) {
  const MdParameters par = ctx.setup.parameters(ctx.config.md.skin);
  if (ctx.resume_from) return MdSystem<D>::from_checkpoint(*ctx.resume_from, par);
  if (!ctx.initial) return relaxed_random_start<D>(ctx);
  Box<D> box{ctx.initial->box_length, ctx.initial->lees_edwards_offset};
  MdSystem<D> sys(particles_from<D>(*ctx.initial), box, par);
  sys.start();
  return sys;
}

template <int D>
RunHeader header_of(const Context& ctx, const MdSystem<D>& sys) {
  RunHeader h;
  h.dimension = D;
  h.box_length = sys.box().L;
  const auto& p = sys.particles();
  h.species.resize(p.size());
  h.radius.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    h.species[p.tag[i]] = p.species[i];
    h.radius[p.tag[i]] = p.radius[i];
  }
  h.config_toml = ctx.config_toml;
  h.mode = "md";
  h.provenance = provenance(ctx.options.command_line, omp_get_max_threads());
  return h;
}

// What a non-finite stop leaves behind, for its message.
std::string kept_checkpoint(const Context& ctx) {
  return fs::exists(ctx.checkpoint) ? fmt::format("the last checkpoint '{}' is kept", ctx.checkpoint.string())
                                    : std::string("no checkpoint had been written");
}

// Stops the run when a coordinate, velocity or force is not finite, or the
// sampled energies overflowed (a runaway particle).
template <int D>
void check_finite(const Context& ctx, const MdSystem<D>& sys, const StateObservables* obs = nullptr) {
  if (auto i = sys.first_non_finite())
    throw NonFiniteError(fmt::format("the run went non-finite at step {}: particle {} (tag) has a non-finite "
                                     "position, velocity or force; {}",
                                     sys.step(), sys.particles().tag[*i], kept_checkpoint(ctx)));
  if (obs && !(std::isfinite(obs->kinetic_energy) && std::isfinite(obs->potential_energy) && std::isfinite(obs->pressure))) {
    const auto& v = sys.particles().velocity;
    std::size_t fastest = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (norm2(v[i]) > norm2(v[fastest])) fastest = i;
    throw NonFiniteError(fmt::format("the run went non-finite at step {}: the energies overflowed (fastest particle {} "
                                     "(tag)); {}",
                                     sys.step(), sys.particles().tag[fastest], kept_checkpoint(ctx)));
  }
}

// A checkpoint is only ever written of a finite state.
template <int D>
void save_checkpoint(const Context& ctx, const MdSystem<D>& sys, RunFileWriter& writer) {
  check_finite(ctx, sys);
  writer.flush();
  Checkpoint c = sys.checkpoint();
  c.config_toml = ctx.config_toml;
  c.frames_written = writer.frames_written();
  c.samples_written = writer.samples_written();
  write_checkpoint(ctx.checkpoint, c);
}

template <int D>
RunStats run_dimension(const Context& ctx) {
  MdSystem<D> sys = initial_system<D>(ctx);
  const auto& out = ctx.config.output;
  const std::int64_t total = ctx.setup.steps, snap = ctx.setup.snapshot_interval;
  RunStats stats;
  stats.particles = std::int64_t(sys.particles().size());
  stats.volume_fraction = volume_fraction(sys.particles(), sys.box());

  RunFileWriter writer = ctx.resume_from
      ? RunFileWriter::reopen(ctx.options.output, ctx.resume_from->frames_written, ctx.resume_from->samples_written)
      : RunFileWriter::create(ctx.options.output, header_of(ctx, sys), ctx.options.overwrite);
  if (!ctx.resume_from) {
    if (ctx.options.overwrite && fs::exists(ctx.checkpoint)) fs::remove(ctx.checkpoint);
    Frame first = sys.frame();
    first.observables = sys.observe();
    check_finite(ctx, sys, &first.observables);
    writer.write_frame(first);
  }

  Progress progress("md", total, stats.particles, ctx.options.quiet);
  const auto start = Clock::now();
  auto last_checkpoint = start;
  const std::int64_t first_step = sys.step();
  const std::int64_t builds_before = sys.pair_list().builds();
  while (sys.step() < total) {
    const std::int64_t next = sys.step() + 1;
    const bool sample = next % out.sample_every == 0;
    const bool frame = (snap > 0 && next % snap == 0) || next == total;
    std::optional<ContactSums<D>> sums;
    try {
      sums = sys.advance(sample || frame);
    } catch (const std::domain_error& e) {  // found by the pair-list rebuild
      throw NonFiniteError(fmt::format("the run went non-finite at step {}: {}; {}", next, e.what(), kept_checkpoint(ctx)));
    }
    if (sums) {
      const StateObservables obs = sys.observables_from(*sums);
      check_finite(ctx, sys, &obs);
      if (sample) writer.append_sample(Sample{next, sys.time(), sys.strain(), obs});
      if (frame) {
        Frame f = sys.frame();
        f.observables = obs;
        writer.write_frame(f);
      }
    }
    if (sample || next % 1000 == 0 || next == total) check_finite(ctx, sys);
    progress.update(next, sys.strain());
    if (g_stop_signal) {
      save_checkpoint(ctx, sys, writer);
      progress.finish();
      log_line(ctx, fmt::format("stopped by signal {} at step {}: checkpoint '{}' written; continue with --resume",
                                int(g_stop_signal), sys.step(), ctx.checkpoint.string()));
      stats.exit_code = 130;
      break;
    }
    if (out.checkpoint_every > 0 && seconds_since(last_checkpoint) >= out.checkpoint_every) {
      save_checkpoint(ctx, sys, writer);
      last_checkpoint = Clock::now();
    }
  }
  stats.wall_seconds = seconds_since(start);
  stats.steps_run = sys.step() - first_step;
  stats.builds = sys.pair_list().builds() - builds_before;
  stats.engine_bytes = sys.particles().memory_bytes() + sys.pair_list().memory_bytes();
  progress.finish();
  if (stats.exit_code == 0) save_checkpoint(ctx, sys, writer);
  return stats;
}

nlohmann::json estimate_json(const MeanEstimate& e) {
  return {{"mean", std::isfinite(e.mean) ? nlohmann::json(e.mean) : nlohmann::json()},
          {"stderr", std::isfinite(e.stderr_) ? nlohmann::json(e.stderr_) : nlohmann::json()}};
}

// Steady-state statistics from the run file's series, printed and written.
void summarise(const Context& ctx, const RunStats& stats) {
  const auto samples = RunFileReader(ctx.options.output).samples();
  std::vector<double> sigma, pressure, z;
  for (const auto& s : samples)
    if (s.strain > ctx.config.output.steady_strain) {
      sigma.push_back(s.observables.shear_stress);
      pressure.push_back(s.observables.pressure);
      z.push_back(s.observables.coordination);
    }
  const MeanEstimate es = block_average(sigma), ep = block_average(pressure), ez = block_average(z);
  const double rate = stats.wall_seconds > 0 ? double(stats.steps_run) * double(stats.particles) / stats.wall_seconds : 0;
  const int d = ctx.config.system.dimension;
  fmt::print("granflow md: {}D, N = {}, phi = {:.4f}, shear rate {:g}/t0 ({})\n", d, stats.particles,
             stats.volume_fraction, ctx.config.shear.rate, ctx.config.shear.scheme);
  fmt::print("  {} steps in {:.1f} s: {:.3g} atom-steps/s, {} pair-list builds\n", stats.steps_run, stats.wall_seconds,
             rate, stats.builds);
  if (sigma.empty()) {
    fmt::print("  no samples with strain > {} (output.steady_strain): no steady-state means\n",
               ctx.config.output.steady_strain);
  } else {
    fmt::print("  steady state (strain > {}, {} samples):\n", ctx.config.output.steady_strain, sigma.size());
    fmt::print("    shear stress sigma = {:.6g} +- {:.2g}\n", es.mean, es.stderr_);
    fmt::print("    pressure p         = {:.6g} +- {:.2g}\n", ep.mean, ep.stderr_);
    fmt::print("    coordination Z     = {:.4f} +- {:.2g}\n", ez.mean, ez.stderr_);
  }
  fmt::print("  run file: {}\n", ctx.options.output.string());
  if (ctx.options.summary_json.empty()) return;
  nlohmann::json j;
  j["dimension"] = d;
  j["particles"] = stats.particles;
  j["volume_fraction"] = stats.volume_fraction;
  j["steps"] = stats.steps_run;
  j["wall_seconds"] = stats.wall_seconds;
  j["atom_steps_per_second"] = rate;
  j["pair_list_builds"] = stats.builds;
  j["engine_bytes_per_particle"] = double(stats.engine_bytes) / double(stats.particles);
  j["threads"] = omp_get_max_threads();
  j["steady_samples"] = sigma.size();
  const auto put = [&](const char* name, const MeanEstimate& e) {
    const auto v = estimate_json(e);
    j[std::string("mean_") + name] = v["mean"];
    j[std::string("mean_") + name + "_stderr"] = v["stderr"];
  };
  put("shear_stress", es);
  put("pressure", ep);
  put("coordination", ez);
  j["run_file"] = ctx.options.output.string();
  const fs::path tmp = ctx.options.summary_json.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    if (!f) throw IoError(fmt::format("cannot write '{}'", ctx.options.summary_json.string()));
  }
  fs::rename(tmp, ctx.options.summary_json);
}

}  // namespace

fs::path checkpoint_path_for(const fs::path& output) {
  fs::path p = output;
  p.replace_extension();
  return p.string() + ".checkpoint.h5";
}

int run_md(const MdRunOptions& options) {
  if (options.threads < 0) throw ConfigError(fmt::format("--threads {}: must be >= 1", options.threads));
  if (options.resume && options.overwrite) throw ConfigError("--resume and --overwrite exclude each other");
  if (options.threads > 0) omp_set_num_threads(options.threads);
  Context ctx{options, load_config(options.config_file, options.overrides), {}, {}, checkpoint_path_for(options.output),
              {}, {}};
  ctx.setup = derive_md_setup(ctx.config);
  ctx.config_toml = to_toml(ctx.config, false);
  check_outputs(ctx);
  const auto& sc = ctx.config.system;
  if (!ctx.resume_from) {
    if (sc.initial == "random") {
      const double l = sc.dimension == 3 ? box_length_for<3>(sc.particles, sc.size_ratio, sc.volume_fraction)
                                         : box_length_for<2>(sc.particles, sc.size_ratio, sc.volume_fraction);
      check_box_size(ctx.config, l, kSmallRadius * sc.size_ratio);
    } else {
      ctx.initial = read_initial_state(sc.initial, sc.dimension);
      double rmax = 0;
      for (double r : ctx.initial->radius) rmax = std::max(rmax, r);
      check_box_size(ctx.config, ctx.initial->box_length, rmax);
      log_line(ctx, fmt::format("initial state '{}': N = {}, L = {:.6g}, offset = {:.6g}", sc.initial,
                                ctx.initial->radius.size(), ctx.initial->box_length, ctx.initial->lees_edwards_offset));
    }
  }
  for (const auto& w : ctx.setup.warnings) log_line(ctx, "warning: " + w);

  g_stop_signal = 0;
  auto old_int = std::signal(SIGINT, request_stop);
  auto old_term = std::signal(SIGTERM, request_stop);
  RunStats stats;
  const auto restore_signals = [&] {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  };
  try {
    stats = sc.dimension == 3 ? run_dimension<3>(ctx) : run_dimension<2>(ctx);
  } catch (const Interrupted&) {
    restore_signals();
    log_line(ctx, "stopped by a signal during the initial relaxation; nothing was written");
    return 130;
  } catch (...) {
    restore_signals();
    throw;
  }
  restore_signals();
  if (stats.exit_code == 0) summarise(ctx, stats);
  return stats.exit_code;
}

}  // namespace granflow
