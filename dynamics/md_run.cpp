#include "dynamics/md_run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>

#include "config/config.hpp"
#include "dynamics/md_setup.hpp"
#include "dynamics/md_state.hpp"
#include "dynamics/md_system.hpp"
#include "io/run_file.hpp"
#include "minimisation/fire.hpp"
#include "minimisation/library_versions.hpp"
#include "minimisation/minimise_energy.hpp"
#include "packing.hpp"
#include "run/driver_loop.hpp"
#include "run/progress.hpp"
#include "run/run_guard.hpp"
#include "run/run_outputs.hpp"
#include "run/state_checks.hpp"
#include "run/state_records.hpp"
#include "run/steady_state.hpp"
#include "run/stop_signal.hpp"

namespace granflow::dynamics {
namespace {

struct Context : run::DriverContext {
  using run::DriverContext::DriverContext;
  MdSetup setup;
};

struct RunStats {
  std::int64_t particles = 0, steps_run = 0;
  double wall_seconds = 0, volume_fraction = 0;
  std::int64_t builds = 0;
  std::size_t engine_bytes = 0;  // particle arrays + cell/pair lists + force work arrays
  int exit_code = 0;
};

// The random mixture at an energy minimum (FIRE), at rest.
template <int D>
Particles<D> minimised_random_mixture(const Context& ctx, Box<D>& box) {
  const auto& sc = ctx.config.system;
  Particles<D> p = random_mixture<D>(sc.particles, sc.size_ratio, box, sc.seed);
  PairList<D> list(ctx.config.md.skin, 2.0 * kSmallRadius * sc.size_ratio);
  list.rebuild(p, box, 0.0);
  minimisation::MinimiserSettings settings;
  settings.convergence.tolerance = ctx.config.minimise.force_tolerance;
  settings.max_iterations = ctx.config.minimise.max_iterations;
  settings.interrupt = run::stop_requested;
  minimisation::Fire fire;
  const auto r = with_law(ctx.setup.contact_law, Harmonic{ctx.config.contact.stiffness}, [&](const auto& law) {
    return minimisation::minimise_energy(p, box, list, law, 0.0, fire, settings);
  });
  if (r.status == minimisation::Status::interrupted) throw run::Interrupted{};
  if (r.status != minimisation::Status::converged)
    throw MinimisationError(
        fmt::format("the energy minimisation of the random start ended {} with max|F_i| = {:.3g} "
                    "after {} iterations: raise minimise.max_iterations or loosen minimise.force_tolerance",
                    to_string(r.status), r.max_force, r.iterations));
  run::log_line(ctx.options, fmt::format("minimised the random start: U/N = {:.6g} after {} FIRE iterations",
                                         r.energy / double(p.size()), r.iterations));
  return p;
}

// Random mixture relaxed at zero strain: by the dissipative dynamics until
// K/N < packing.relax_kinetic_energy, or to an energy minimum.
template <int D>
MdSystem<D> relaxed_random_start(const Context& ctx) {
  const auto& sc = ctx.config.system;
  Box<D> box{box_length_for<D>(sc.particles, sc.size_ratio, sc.volume_fraction), 0.0};
  MdParameters par = ctx.setup.parameters(ctx.config.md.skin);
  if (ctx.config.packing.relax == RelaxMethod::minimise)
    return MdSystem<D>(minimised_random_mixture<D>(ctx, box), box, par);
  par.gammadot = 0;
  MdSystem<D> sys(random_mixture<D>(sc.particles, sc.size_ratio, box, sc.seed), box, par);
  sys.start();
  const auto& pk = ctx.config.packing;
  run::Progress progress("relax", pk.relax_max_steps, sc.particles, ctx.options.quiet);
  double k_per_particle = 0;
  while (sys.step() < pk.relax_max_steps && !run::StopSignals::requested()) {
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
  if (run::StopSignals::requested()) throw run::Interrupted{};
  run::log_line(ctx.options,
                fmt::format("relaxed the random start in {} steps: K/N = {:.3g}{}", sys.step(), k_per_particle,
                            k_per_particle < pk.relax_kinetic_energy ? "" : " (packing.relax_max_steps reached)"));
  sys.set_gammadot(ctx.setup.gammadot);
  sys.reset_clock();
  return sys;
}

template <int D>
MdSystem<D> initial_system(const Context& ctx) {
  const MdParameters par = ctx.setup.parameters(ctx.config.md.skin);
  if (ctx.resume_from) return md_from_checkpoint<D>(*ctx.resume_from, par);
  if (!ctx.initial) return relaxed_random_start<D>(ctx);
  Box<D> box{ctx.initial->box_length, ctx.initial->lees_edwards_offset};
  MdSystem<D> sys(run::particles_from<D>(*ctx.initial), box, par);
  if (ctx.config.system.initial_strain == InitialStrain::continue_count) sys.set_strain(ctx.initial->strain);
  return sys;
}

template <int D>
void save(const Context& ctx, const MdSystem<D>& sys, io::RunFileWriter& writer) {
  run::check_finite_state(sys.particles(), sys.step(), ctx.checkpoint);  // never checkpoint a non-finite state
  run::save_checkpoint(md_checkpoint_header(sys), run::engine_arrays(sys.particles(), sys.pair_list()), writer,
                       ctx.checkpoint, ctx.config_toml);
}

// One MD step with its samples and frames, for run_steps.
template <int D>
struct MdStepper {
  const Context& ctx;
  MdSystem<D>& sys;
  io::RunFileWriter& writer;

  std::int64_t step() const { return sys.step(); }
  double strain() const { return sys.strain(); }
  void save() { dynamics::save(ctx, sys, writer); }

  void advance() {
    const auto& out = ctx.config.output;
    const std::int64_t total = ctx.setup.steps, snap = ctx.setup.snapshot_interval;
    const std::int64_t next = sys.step() + 1;
    const bool sample = next % out.sample_every == 0;
    const bool frame = (snap > 0 && next % snap == 0) || next == total;
    const bool rattlers = frame || (out.rattler_every > 0 && next % out.rattler_every == 0);
    std::optional<ContactSums<D>> sums;
    try {
      sums = sys.advance(sample || frame);
    } catch (const NonFiniteError& e) {  // found by the pair-list rebuild
      throw NonFiniteError(fmt::format("the run went non-finite at step {}: {}; {}", next, e.what(),
                                       run::kept_checkpoint_note(ctx.checkpoint)));
    }
    if (sums) {
      const StateObservables obs = sys.observables_from(*sums, rattlers);
      // A non-finite position is caught in the step itself (it forces a
      // rebuild, whose check names the particle); a sample checks its sums.
      run::check_finite_sums(sys.particles(), sys.step(), ctx.checkpoint, obs);
      if (sample) writer.append_sample(io::Sample{next, sys.time(), sys.strain(), obs});
      if (frame) {
        io::Frame f = md_frame(sys);
        f.observables = obs;
        writer.write_frame(f);
      }
    }
    if (next % 1000 == 0 || next == total) run::check_finite_state(sys.particles(), sys.step(), ctx.checkpoint);
  }
};

template <int D>
RunStats run_dimension(Context& ctx) {
  MdSystem<D> sys = initial_system<D>(ctx);
  // The system holds its own copy now: the input's arrays would stay beside it for the whole run.
  ctx.initial.reset();
  if (ctx.resume_from) drop_arrays(*ctx.resume_from);
  RunStats stats;
  stats.particles = std::int64_t(sys.particles().size());
  stats.volume_fraction = volume_fraction(sys.particles(), sys.box());

  io::RunFileWriter writer = run::open_run_file(ctx, [&] {
    return run::run_header(sys.particles(), sys.box().L, ctx.config_toml, "md", io::RunContents::md(),
                           ctx.options.command_line, minimisation::library_versions());
  });
  if (!ctx.resume_from) {
    // The first frame's sums come from the force evaluation of its state,
    // as every sampled step's do.
    const ContactSums<D> sums = sys.start();
    io::Frame first = md_frame(sys);
    first.observables = sys.observables_from(sums, true);
    run::check_finite_state(sys.particles(), sys.step(), ctx.checkpoint);
    run::check_finite_sums(sys.particles(), sys.step(), ctx.checkpoint, first.observables);
    writer.write_frame(first);
  }

  const std::int64_t builds_before = sys.pair_list().builds();
  MdStepper<D> stepper{ctx, sys, writer};
  const run::LoopTotals loop = run::run_steps(stepper, ctx, "md", ctx.setup.steps, stats.particles);
  stats.wall_seconds = loop.wall_seconds;
  stats.steps_run = loop.steps_run;
  stats.exit_code = loop.exit_code;
  stats.builds = sys.pair_list().builds() - builds_before;
  stats.engine_bytes = sys.particles().memory_bytes() + sys.pair_list().memory_bytes();
  return stats;
}

// Steady-state statistics from the run file's series, printed and written.
nlohmann::json summarise(const Context& ctx, const RunStats& stats) {
  const run::SteadyState ss =
      run::steady_state(io::RunFileReader(ctx.options.output).samples(), ctx.config.output.steady_strain);
  const double rate =
      stats.wall_seconds > 0 ? double(stats.steps_run) * double(stats.particles) / stats.wall_seconds : 0;
  const int d = ctx.config.system.dimension;
  fmt::print("granflow md: {}D, N = {}, phi = {:.4f}, shear rate {:g}/t0 ({})\n", d, stats.particles,
             stats.volume_fraction, ctx.config.shear.rate, choice_name(ctx.config.shear.scheme));
  fmt::print("  {} steps in {:.1f} s: {:.3g} atom-steps/s, {} pair-list builds\n", stats.steps_run, stats.wall_seconds,
             rate, stats.builds);
  run::print_steady_state(ss, ctx.config.output.steady_strain);
  fmt::print("  run file: {}\n", ctx.options.output.string());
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
  j["steady_samples"] = ss.samples;
  run::put_estimate(j, "shear_stress", ss.shear_stress);
  run::put_estimate(j, "pressure", ss.pressure);
  run::put_estimate(j, "coordination", ss.coordination);
  j["run_file"] = ctx.options.output.string();
  return j;
}

}  // namespace

int run_md(const run::DriverOptions& options) {
  Context ctx(options);
  ctx.setup = derive_md_setup(ctx.config);
  ctx.prepare_outputs();
  const auto& sc = ctx.config.system;
  if (ctx.initial)
    run::log_line(
        options,
        fmt::format("initial state '{}': N = {}, L = {:.6g}, offset = {:.6g}, strain = {:.6g}{}", sc.initial,
                    ctx.initial->radius.size(), ctx.initial->box_length, ctx.initial->lees_edwards_offset,
                    ctx.initial->strain,
                    sc.initial_strain == InitialStrain::zero ? " (counted from zero: system.initial_strain)" : ""));
  for (const auto& w : ctx.setup.warnings) run::log_line(options, "warning: " + w);
  return run::guarded_run(
      options, "initial relaxation", [&] { return sc.dimension == 3 ? run_dimension<3>(ctx) : run_dimension<2>(ctx); },
      [&](const RunStats& stats) { return summarise(ctx, stats); });
}

}  // namespace granflow::dynamics
