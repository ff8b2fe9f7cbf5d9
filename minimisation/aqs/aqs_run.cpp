#include "minimisation/aqs/aqs_run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

#include "config/config.hpp"
#include "errors.hpp"
#include "io/run_file.hpp"
#include "minimisation/aqs/aqs_events.hpp"
#include "minimisation/aqs/aqs_setup.hpp"
#include "minimisation/aqs/aqs_system.hpp"
#include "minimisation/library_versions.hpp"
#include "minimisation/minimiser.hpp"
#include "packing.hpp"
#include "run/driver_loop.hpp"
#include "run/run_guard.hpp"
#include "run/run_outputs.hpp"
#include "run/state_checks.hpp"
#include "run/state_records.hpp"
#include "run/steady_state.hpp"
#include "run/stop_signal.hpp"
#include "statistics.hpp"

namespace granflow::aqs {
namespace {

using minimisation::MinimiserResult;
using minimisation::Status;

struct Context : run::DriverContext {
  using run::DriverContext::DriverContext;
  AqsSetup setup;
  std::unique_ptr<minimisation::Minimiser> minimiser;
};

// What the summary takes from the loop; the rest it reads from the run file's tables.
struct Totals {
  std::int64_t particles = 0, steps = 0;
  double seconds = 0;
  int exit_code = 0;
};

// A minimisation that did not converge is an error naming the step, the
// residual and the key that raises the budget.
void require_converged(const MinimiserResult& r, const Context& ctx, const std::string& where) {
  if (r.status == Status::converged) return;
  const std::string what = fmt::format(
      "{}: the {} minimisation ended {} after {} iterations ({} force evaluations) "
      "with max|F_i| = {:.3g} (residual {:.3g}, tolerance minimise.force_tolerance = {:g})",
      where, choice_name(ctx.config.aqs.minimiser), to_string(r.status), r.iterations, r.force_evaluations, r.max_force,
      r.residual, ctx.config.minimise.force_tolerance);
  if (r.status == Status::non_finite) throw NonFiniteError(what);
  throw MinimisationError(what + (r.status == Status::max_iterations
                                      ? "; raise minimise.max_iterations or loosen minimise.force_tolerance"
                                      : "; try another aqs.minimiser or a looser minimise.force_tolerance"));
}

template <int D>
AqsSystem<D> initial_system(const Context& ctx) {
  const auto& sc = ctx.config.system;
  const double skin = ctx.config.md.skin;
  if (ctx.resume_from) {
    const io::Checkpoint& c = *ctx.resume_from;
    AqsSystem<D> s(run::particles_from<D>(c), Box<D>{c.box_length, c.continuous_offset}, skin, ctx.setup.law, c.strain,
                   ctx.setup.contact_law);
    s.restore(c.strain, run::unflatten<D>(c.build_position), c.build_offset, c.build_strain);
    return s;
  }
  std::optional<AqsSystem<D>> s;
  if (ctx.initial) {
    const double strain = sc.initial_strain == InitialStrain::continue_count ? ctx.initial->strain : 0.0;
    s.emplace(run::particles_from<D>(*ctx.initial), Box<D>{ctx.initial->box_length, ctx.initial->lees_edwards_offset},
              skin, ctx.setup.law, strain, ctx.setup.contact_law);
  } else {
    Box<D> box{box_length_for<D>(sc.particles, sc.size_ratio, sc.volume_fraction), 0.0};
    s.emplace(random_mixture<D>(sc.particles, sc.size_ratio, box, sc.seed), box, skin, ctx.setup.law, 0.0,
              ctx.setup.contact_law);
  }
  s->start();
  // AQS starts from an energy minimum at the initial strain; a stop request
  // ends it (nothing is written yet). Each step's minimisation runs to its
  // end, and the request is taken after the step.
  minimisation::MinimiserSettings settings = ctx.setup.settings;
  settings.interrupt = run::stop_requested;
  const MinimiserResult r = s->minimise(*ctx.minimiser, settings);
  if (r.status == Status::interrupted) throw run::Interrupted{};
  require_converged(r, ctx, "the initial state");
  run::log_line(ctx.options, fmt::format("initial minimum: U/N = {:.6g} after {} iterations ({} force evaluations)",
                                         r.energy / double(s->particles().size()), r.iterations, r.force_evaluations));
  return std::move(*s);
}

template <int D>
io::TableRow step_row(const AqsSystem<D>& s, std::int64_t step, const StateObservables& o, const MinimiserResult& r,
                      std::int64_t tries, std::int64_t tried_evaluations) {
  io::TableRow row;
  // iterations and force_evaluations: the accepted minimisation; minimisations
  // and all_force_evaluations also count the tries a bisection reverted.
  row.counts = {{"step", step},
                {"iterations", r.iterations},
                {"force_evaluations", r.force_evaluations},
                {"minimisations", tries},
                {"all_force_evaluations", tried_evaluations + r.force_evaluations}};
  row.values = {{"strain", {s.strain()}, {}, "1"},
                {"potential_energy", {o.potential_energy}, {}, "k_s length^2 (code units)"},
                {"pressure_tensor", o.pressure_tensor, {hsize_t(D), hsize_t(D)}, "k_s / length^(d-2) (code units)"},
                {"pressure", {o.pressure}, {}, "k_s / length^(d-2) (code units)"},
                {"shear_stress", {o.shear_stress}, {}, "k_s / length^(d-2) (code units)"},
                {"coordination", {o.coordination}, {}, "1"},
                {"residual", {r.residual}, {}, "k_s length (code units)"}};
  return row;
}

// A coarse adaptive move (2 or more strain steps) is kept when the energy
// it lost against the trapezoid rule's elastic loading, V dgamma (sigma0 +
// sigma1) / 2 - (U1 - U0), is at most this fraction of V sigma0 strain_step,
// the loading of one strain step (a fixed run finds an event only where a
// drop exceeds it). Not larger: the minimum a long affine jump lands in can
// differ from the fixed run's by a rearrangement the loading hides, and the
// trajectories then part (3D, N = 1024, steady state: with 0.25 one of 6
// events moved 5e-4 in strain; with 0.01 and 0.001 all 6 were the fixed
// run's; bench/RESULTS.md, 2026-12-25).
constexpr double kReleaseFraction = 0.01;

template <int D>
struct Runner {
  const Context& ctx;
  AqsSystem<D> sys;
  io::RunFileWriter writer;
  std::int64_t steps_done = 0;         // full strain steps done
  std::vector<Vec<D>> frame_position;  // at the last frame (tag order), for its displacement
  double frame_strain = 0;

  io::Frame frame(bool with_rattlers) const {
    io::Frame f =
        run::frame_of(sys.particles(), sys.box(), steps_done, std::numeric_limits<double>::quiet_NaN(), sys.strain());
    f.displacement = run::flatten(sys.nonaffine_displacement(frame_position, frame_strain));
    f.observables = sys.observe(with_rattlers);
    return f;
  }

  void write_frame() {
    writer.write_frame(frame(true));
    frame_position = sys.positions_by_tag();
    frame_strain = sys.strain();
  }

  void save() {
    run::check_finite_state(sys.particles(), steps_done, ctx.checkpoint);
    io::Checkpoint c;
    run::put_engine_state(c, sys.box(), sys.pair_list());
    c.step = steps_done;
    c.strain = sys.strain();
    c.reference_strain = frame_strain;
    io::CheckpointArrays arrays = run::engine_arrays(sys.particles(), sys.pair_list());
    arrays.reference_position = run::flat_view(frame_position);
    run::save_checkpoint(c, arrays, writer, ctx.checkpoint, ctx.config_toml);
  }

  // One minimisation after an affine step dgamma from the current state;
  // affine_energy is U right after the affine step.
  MinimiserResult try_step(double dgamma, double& affine_energy) {
    sys.apply_strain(dgamma);
    affine_energy = sys.energy();
    return sys.minimise(*ctx.minimiser, ctx.setup.step_settings);
  }

  void record_event(const typename AqsSystem<D>::Saved& before, double energy_drop, double release,
                    double stress_drop) {
    const std::vector<Vec<D>> du = sys.nonaffine_displacement(positions_by_tag(before.particles), before.strain);
    const EventMeasures m = measure_event(du, sys.positions_by_tag(), sys.box(), ctx.config.aqs.moved_threshold);
    const std::int64_t index = writer.table_rows("events");  // continues across a resume
    io::TableRow row;
    row.counts = {{"step", steps_done + 1}, {"event", index}, {"moved_particles", m.moved_particles}};
    row.values = {{"strain", {sys.strain()}, {}, "1"},
                  {"strain_before", {before.strain}, {}, "1"},
                  {"energy_drop", {energy_drop}, {}, "k_s length^2 (code units)"},
                  {"release", {release}, {}, "k_s length^2 (code units)"},
                  {"stress_drop", {stress_drop}, {}, "k_s / length^(d-2) (code units)"},
                  {"participation_ratio", {m.participation_ratio}, {}, "1"},
                  {"radius_of_gyration", {m.radius_of_gyration}, {}, "length (code units)"}};
    writer.append_table_row("events", row);
    if (energy_drop >= ctx.config.aqs.field_min_drop) {
      io::TableRow field;
      field.counts = {{"event", index}};
      field.values = {
          {"displacement", run::flatten(du), {hsize_t(du.size()), hsize_t(D)}, "length (code units), tag order"}};
      writer.append_table_row("event_fields", field);
    }
  }

  std::int64_t tries = 0, tried_evaluations = 0;  // minimisations reverted since the last row

  // One full strain step, bisected around energy drops when refining.
  void full_step() {
    const auto& a = ctx.config.aqs;
    const double target = sys.strain() + a.strain_step;
    double h = a.strain_step;
    // Before each sub-step: the state after the last accepted one (a revert restores it).
    StateObservables o0 = sys.observe(false);
    while (sys.strain() < target - 1e-3 * a.min_strain_step) {
      const double dgamma = std::min(h, target - sys.strain());
      const auto before = sys.save();
      double affine_energy = 0;
      const MinimiserResult r = try_step(dgamma, affine_energy);
      if (r.status != Status::converged) {
        sys.revert(before);
        save();  // the last good state stays checkpointed
        require_converged(r, ctx,
                          fmt::format("AQS step {} (strain {:.8g} -> {:.8g})", steps_done + 1, before.strain,
                                      before.strain + dgamma));
      }
      const StateObservables o1 = sys.observe(false);
      const double drop = o0.potential_energy - o1.potential_energy;
      const bool event = drop > a.event_threshold;
      if (event && a.refine && dgamma > a.min_strain_step) {
        sys.revert(before);
        h = 0.5 * dgamma;
        ++tries;
        tried_evaluations += r.force_evaluations;
        continue;
      }
      writer.append_table_row("aqs", step_row(sys, steps_done + 1, o1, r, tries + 1, tried_evaluations));
      tries = tried_evaluations = 0;
      if (event) record_event(before, drop, affine_energy - o1.potential_energy, o0.shear_stress - o1.shear_stress);
      o0 = o1;
      h = std::min(2 * h, a.strain_step);  // after a refined event the step grows back
    }
    ++steps_done;
  }

  // The adaptive step (aqs.max_strain_step > 0): from full step k the move
  // is 2^j strain steps, 2^j the largest power of two dividing k, at most
  // max_steps_per_move, and it stops at the next frame or the end, so the
  // step doubles along an elastic branch and depends on k alone (a resume
  // continues bit for bit with nothing more saved). A move of one step is
  // full_step(), the fixed refined step itself, bisection included. A longer
  // move is kept only when the stress is positive and did not fall and the
  // energy lost against the elastic loading is below kReleaseFraction of one
  // step's loading, i.e. it crossed no rearrangement a fixed run could see;
  // otherwise it is reverted and halved, from the same k, down to one step.
  // So each event is found in the fixed run's step by its bisection, from
  // the same state up to the minimiser's tolerance, unless a rearrangement
  // too small to see sent the long move to another minimum (docs/physics.md
  // section 6).
  void adaptive_advance() {
    const auto& a = ctx.config.aqs;
    const std::int64_t cap = ctx.setup.max_steps_per_move;
    const std::int64_t snap = a.snapshot_every, total = ctx.setup.steps;
    const std::int64_t next_frame = snap > 0 ? (steps_done / snap + 1) * snap : total;
    const std::int64_t stop = std::min(next_frame, total);
    std::int64_t limit = cap;  // halved while a move fails
    for (;;) {
      const std::int64_t k = steps_done;
      const std::int64_t n = std::min({k == 0 ? cap : (k & -k), cap, limit, stop - k});
      if (n == 1) {
        full_step();
      } else {
        const StateObservables o0 = sys.observe(false);
        const auto before = sys.save();
        const double dgamma = double(n) * a.strain_step;
        double affine_energy = 0;
        const MinimiserResult r = try_step(dgamma, affine_energy);
        // A long move that does not converge is halved like a suspect one:
        // one step's full_step() reports the failure if it persists.
        bool elastic = r.status == Status::converged;
        StateObservables o1;
        if (elastic) {
          o1 = sys.observe(false);
          const double volume = std::pow(sys.box().L, D);
          const double lost =
              0.5 * volume * dgamma * (o0.shear_stress + o1.shear_stress) - (o1.potential_energy - o0.potential_energy);
          elastic = o0.shear_stress > 0 && o1.shear_stress >= o0.shear_stress &&
                    lost <= kReleaseFraction * volume * o0.shear_stress * a.strain_step;
        }
        if (!elastic) {
          sys.revert(before);
          limit = n / 2;
          ++tries;
          tried_evaluations += r.force_evaluations;
          continue;
        }
        writer.append_table_row("aqs", step_row(sys, k + n, o1, r, tries + 1, tried_evaluations));
        tries = tried_evaluations = 0;
        steps_done = k + n;
      }
      limit = cap;
      if (steps_done >= stop) break;
    }
    if ((snap > 0 && steps_done % snap == 0) || steps_done == total) write_frame();
  }

  // For run_steps: a full strain step, then its frame when due.
  std::int64_t step() const { return steps_done; }
  double strain() const { return sys.strain(); }
  void advance() {
    if (ctx.config.aqs.max_strain_step > 0) return adaptive_advance();
    const std::int64_t total = ctx.setup.steps, snap = ctx.config.aqs.snapshot_every;
    full_step();
    if ((snap > 0 && steps_done % snap == 0) || steps_done == total) write_frame();
  }
};

template <int D>
Totals run_dimension(Context& ctx) {
  AqsSystem<D> sys = initial_system<D>(ctx);
  ctx.initial.reset();  // the system holds its own copy now
  io::RunFileWriter writer = run::open_run_file(ctx, [&] {
    return run::run_header(sys.particles(), sys.box().L, ctx.config_toml, "aqs", io::RunContents::aqs(),
                           ctx.options.command_line, minimisation::library_versions());
  });
  Runner<D> runner{ctx, std::move(sys), std::move(writer), 0, {}, 0};
  Totals totals;
  totals.particles = std::int64_t(runner.sys.particles().size());
  if (ctx.resume_from) {
    runner.steps_done = ctx.resume_from->step;
    runner.frame_position = run::unflatten<D>(ctx.resume_from->reference_position);
    runner.frame_strain = ctx.resume_from->reference_strain;
    drop_arrays(*ctx.resume_from);  // all copied: the system's state and the reference positions
  } else {
    runner.frame_position = runner.sys.positions_by_tag();
    runner.frame_strain = runner.sys.strain();
    runner.write_frame();  // the start: zero displacement
  }
  const run::LoopTotals loop = run::run_steps(runner, ctx, "aqs", ctx.setup.steps, totals.particles);
  totals.steps = loop.steps_run;
  totals.seconds = loop.wall_seconds;
  totals.exit_code = loop.exit_code;
  return totals;
}

nlohmann::json summarise(const Context& ctx, const Totals& t) {
  const io::RunFileReader reader(ctx.options.output);
  // Over the whole run file (a resumed run included), from its tables.
  const auto iterations = reader.table_counts("aqs", "iterations");
  const auto evaluations = reader.table_counts("aqs", "force_evaluations");
  const auto strain = reader.table_column("aqs", "strain");
  const auto sigma = reader.table_column("aqs", "shear_stress");
  std::vector<double> drops =
      reader.has_table("events") ? reader.table_column("events", "energy_drop") : std::vector<double>{};
  std::vector<double> steady;
  for (std::size_t i = 0; i < sigma.size(); ++i)
    if (strain[i] > ctx.config.output.steady_strain) steady.push_back(sigma[i]);
  const auto mean = [](const auto& v) {
    double s = 0;
    for (auto x : v) s += double(x);
    return v.empty() ? std::numeric_limits<double>::quiet_NaN() : s / double(v.size());
  };
  const MeanEstimate es = block_average(steady);
  const double per_step = t.steps > 0 ? t.seconds / double(t.steps) : std::numeric_limits<double>::quiet_NaN();
  fmt::print("granflow aqs: {}D, N = {}, strain step {:g}, {} ({})\n", ctx.config.system.dimension, t.particles,
             ctx.config.aqs.strain_step, choice_name(ctx.config.aqs.minimiser),
             ctx.config.aqs.max_strain_step > 0
                 ? fmt::format("adaptive step up to {:g}, events refined", ctx.config.aqs.max_strain_step)
                 : (ctx.config.aqs.refine ? "events refined" : "events at step resolution"));
  fmt::print(
      "  {} steps in {:.1f} s ({:.3g} s per step), {:.1f} iterations and {:.1f} force evaluations per minimisation\n",
      t.steps, t.seconds, per_step, mean(iterations), mean(evaluations));
  fmt::print("  {} events, mean energy drop {:.4g}\n", drops.size(), mean(drops));
  if (steady.empty())
    fmt::print("  no steps with strain > {} (output.steady_strain): no steady-state stress\n",
               ctx.config.output.steady_strain);
  else
    fmt::print("  steady state (strain > {}): shear stress sigma = {:.6g} +- {:.2g}\n", ctx.config.output.steady_strain,
               es.mean, es.stderr_);
  fmt::print("  run file: {}\n", ctx.options.output.string());
  const auto value = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  nlohmann::json j;
  j["dimension"] = ctx.config.system.dimension;
  j["particles"] = t.particles;
  j["aqs_steps"] = strain.empty() ? 0 : reader.table_counts("aqs", "step").back();
  // The cost of the step scheme: every minimisation (the tries a bisection
  // reverted included) and its force evaluations, per unit strain of the run.
  const auto tries = reader.table_counts("aqs", "minimisations");
  const auto all_evaluations = reader.table_counts("aqs", "all_force_evaluations");
  double n_tries = 0, n_evaluations = 0;
  for (auto x : tries) n_tries += double(x);
  for (auto x : all_evaluations) n_evaluations += double(x);
  const double strain_run = double(j["aqs_steps"].get<std::int64_t>()) * ctx.config.aqs.strain_step;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  j["accepted_minimisations"] = iterations.size();
  j["minimisations"] = std::int64_t(n_tries);
  j["minimisations_per_unit_strain"] = value(strain_run > 0 ? n_tries / strain_run : nan);
  j["force_evaluations_per_unit_strain"] = value(strain_run > 0 ? n_evaluations / strain_run : nan);
  j["adaptive_step"] = ctx.config.aqs.max_strain_step > 0;
  j["events"] = drops.size();
  j["mean_iterations_per_step"] = value(mean(iterations));
  j["mean_force_evaluations_per_step"] = value(mean(evaluations));
  j["seconds_per_step"] = value(per_step);
  j["wall_seconds"] = t.seconds;
  j["threads"] = omp_get_max_threads();
  run::put_estimate(j, "shear_stress", es);
  j["mean_energy_drop"] = value(mean(drops));
  j["minimiser"] = choice_name(ctx.config.aqs.minimiser);
  j["run_file"] = ctx.options.output.string();
  return j;
}

}  // namespace

int run_aqs(const run::DriverOptions& options) {
  Context ctx(options);
  const auto& sc = ctx.config.system;
  ctx.prepare_outputs();
  double max_radius = kSmallRadius * sc.size_ratio;
  if (ctx.initial)
    for (double r : ctx.initial->radius) max_radius = std::max(max_radius, r);
  ctx.setup = derive_aqs_setup(ctx.config, max_radius);
  ctx.minimiser = minimisation::make_minimiser(ctx.config.aqs.minimiser);
  return run::guarded_run(
      options, "initial minimisation",
      [&] { return sc.dimension == 3 ? run_dimension<3>(ctx) : run_dimension<2>(ctx); },
      [&](const Totals& t) { return summarise(ctx, t); });
}

}  // namespace granflow::aqs
