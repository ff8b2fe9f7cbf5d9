// `granflow import lammps DUMP [--log LOG] [--series FILE] -o RUN.h5`:
// other programs' output as granflow run files (src/run/import_lammps.hpp).
#include <fmt/format.h>

#include <memory>

#include "cli/commands.hpp"
#include "run/import_lammps.hpp"

namespace granflow::cli {

namespace {

struct ImportCliOptions {
  run::LammpsImportOptions lammps;
  double rate = 0, timestep = 0, initial_strain = 0;
  bool quiet = false;
};

int run_import_lammps(ImportCliOptions& o, bool has_rate, bool has_timestep, bool has_initial_strain) {
  if (has_rate) o.lammps.rate = o.rate;
  if (has_timestep) o.lammps.timestep = o.timestep;
  if (has_initial_strain) o.lammps.initial_strain = o.initial_strain;
  const run::LammpsImportSummary s = run::import_lammps(o.lammps);
  if (!o.quiet) {
    fmt::print(
        "granflow import: {} frames (steps {} to {}, strain {:.6g} to {:.6g}) of '{}' ({}D, N = {}, L = {:.6g}) "
        "and {} series samples into '{}'\n",
        s.frames, s.first_step, s.last_step, s.first_strain, s.last_strain, o.lammps.dump.string(), s.dimension,
        s.particles, s.box_length, s.samples, o.lammps.output.string());
    for (const std::string& note : s.notes) fmt::print("note: {}\n", note);
  }
  return 0;
}

}  // namespace

void add_import_command(CLI::App& app, Action& action, const std::string& command_line) {
  CLI::App* cmd = app.add_subcommand("import", "Import another program's output as a granflow run file");
  cmd->require_subcommand(1);
  auto opt = std::make_shared<ImportCliOptions>();
  opt->lammps.command_line = command_line;
  CLI::App* lmp = cmd->add_subcommand(
      "lammps",
      "A LAMMPS text dump (dump custom: id, x y z | xs ys zs, vx vy vz, radius | diameter) and its thermo "
      "log or a fix print series as an md run file (docs/importing_lammps.md)");
  run::LammpsImportOptions& l = opt->lammps;
  lmp->add_option("dump", l.dump, "LAMMPS text dump (one or many frames)")->required();
  lmp->add_option("-o,--output", l.output, "run file to write (.h5)")->required();
  lmp->add_option("--log", l.log, "LAMMPS log: thermo columns (energy, Pxy, Xy), timestep, fix deform erate, version");
  lmp->add_option("--series", l.series, "two-column fix print file (step, potential energy) for the energy series");
  auto* rate = lmp->add_option("--rate", opt->rate,
                               "shear rate gammadot in the dump's 1/time (default: the log's fix deform xy erate)");
  auto* dt =
      lmp->add_option("--timestep", opt->timestep, "MD time step in the dump's time (default: the log's timestep)");
  lmp->add_option("--velocities", l.velocities,
                  "what the dump's velocities are: remap-v or sllod (lab frame; the affine flow at each particle's y "
                  "is subtracted), remap-x (the same, with a note), nonaffine (kept)")
      ->capture_default_str();
  lmp->add_option("--length-unit", l.length_unit,
                  "the dump's length of granflow's unit 2 R_S, or small-diameter (twice the smallest radius)")
      ->capture_default_str();
  lmp->add_option("--time-unit", l.time_unit, "the dump's time of granflow's unit sqrt(m/k_s)")->capture_default_str();
  lmp->add_option("--energy-unit", l.energy_unit, "the dump's energy of k_s (2 R_S)^2 (default: length unit squared)");
  lmp->add_option("--energy-column", l.energy_column, "thermo column of the potential energy")->capture_default_str();
  lmp->add_option("--energy-per-atom", l.energy_per_atom,
                  "the energies are per atom (times N): auto (the log's thermo_modify norm), yes or no")
      ->capture_default_str();
  lmp->add_option("--dimension", l.dimension, "2 or 3 (default: the log's dimension, else 3 when the dump has z)");
  auto* strain =
      lmp->add_option("--initial-strain", opt->initial_strain, "strain of the first frame (default: its tilt xy / L)");
  lmp->add_option("--restitution", l.restitution,
                  "contact.restitution stored in the config (t0 = eta/k_s of shear.rate)")
      ->capture_default_str();
  lmp->add_option("--steady-strain", l.steady_strain, "output.steady_strain stored in the config (fssa's steady state)")
      ->capture_default_str();
  lmp->add_flag("--allow-gaps", l.allow_gaps, "accept frames that do not come at one step interval");
  lmp->add_flag("--overwrite", l.overwrite, "replace an existing output file");
  lmp->add_flag("-q,--quiet", opt->quiet, "print nothing on success");
  lmp->callback([&action, opt, rate, dt, strain] {
    const bool r = rate->count() > 0, t = dt->count() > 0, s = strain->count() > 0;
    action = [opt, r, t, s] { return run_import_lammps(*opt, r, t, s); };
  });
}

}  // namespace granflow::cli
