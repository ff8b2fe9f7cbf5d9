#include "run/import_lammps.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>

#include "box.hpp"
#include "config/config.hpp"
#include "io/atomic_write.hpp"
#include "io/lammps_dump.hpp"
#include "io/lammps_log.hpp"
#include "io/provenance.hpp"
#include "io/run_file.hpp"
#include "io/sha256.hpp"
#include "io/xyz.hpp"

namespace granflow::run {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double positive(double v, const char* option) {
  if (!(std::isfinite(v) && v > 0))
    throw ConfigError(fmt::format("{} {}: must be a positive finite number", option, v));
  return v;
}

// 3 when the first ATOMS line of the dump has a z, zs or zu column, else 2.
int dump_dimension(const fs::path& dump) {
  std::ifstream in(dump);
  std::string s;
  for (int n = 0; n < 64 && std::getline(in, s); ++n)
    if (s.rfind("ITEM: ATOMS", 0) == 0) {
      for (auto t : io::text_io::split_whitespace(s))
        if (t == "z" || t == "zs" || t == "zu") return 3;
      return 2;
    }
  return 3;  // the reader then names what is wrong
}

// One sample of the energy series as the files give it (dump units).
struct RawSample {
  std::int64_t step = 0;
  double energy = kNaN, press = kNaN, xy = kNaN, ly = kNaN;
  double p[3][3] = {{kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}};
};

// The rows to use: from the last place where the step goes back (a
// reset_timestep or another run started from zero) on, each step once.
template <class StepOf>
std::size_t last_chain_start(std::size_t n, StepOf step_of) {
  std::size_t first = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (step_of(i) < step_of(i - 1)) first = i;
  return first;
}

struct LogSeries {
  std::vector<RawSample> samples;
  std::string blocks;  // which blocks were used, for the provenance
  bool has_energy = false, has_xy = false, has_pxy = false, has_press = false, has_tensor = false;
};

LogSeries log_series(const io::LammpsLog& log, const fs::path& file, const std::string& energy_column, bool need_energy,
                     std::vector<std::string>& notes) {
  std::vector<const io::ThermoBlock*> blocks;
  for (const io::ThermoBlock& b : log.blocks)
    if (!b.rows.empty()) blocks.push_back(&b);
  if (blocks.empty()) io::text_io::fail(file, log.blocks.front().header_line, "the thermo blocks have no rows");
  // A block that starts before the previous one ended (reset_timestep) starts a new chain.
  std::size_t start = 0;
  for (std::size_t i = 1; i < blocks.size(); ++i)
    if (blocks[i]->rows.front()[0] < blocks[i - 1]->rows.back()[0]) start = i;
  LogSeries out;
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k < log.blocks.size(); ++k)
    for (std::size_t i = start; i < blocks.size(); ++i)
      if (blocks[i] == &log.blocks[k]) used.push_back(k + 1);
  out.blocks = fmt::format("thermo blocks {} of {} (header lines {})", fmt::join(used, ", "), log.blocks.size(), [&] {
    std::vector<std::size_t> lines;
    for (std::size_t i = start; i < blocks.size(); ++i) lines.push_back(blocks[i]->header_line);
    return fmt::format("{}", fmt::join(lines, ", "));
  }());
  if (start > 0)
    notes.push_back(
        fmt::format("'{}': thermo blocks before line {} are not used: the step goes back there "
                    "(reset_timestep); the series is {}",
                    file.string(), blocks[start]->header_line, out.blocks));
  out.has_energy = out.has_xy = out.has_pxy = out.has_press = out.has_tensor = true;
  for (std::size_t i = start; i < blocks.size(); ++i) {
    const io::ThermoBlock& b = *blocks[i];
    const int e = b.column(energy_column);
    if (e < 0 && need_energy)
      io::text_io::fail(file, b.header_line,
                        fmt::format("the thermo columns ({}) have no '{}' (the potential energy; name "
                                    "another column with --energy-column)",
                                    fmt::join(b.columns, " "), energy_column));
    const int xy = b.column("Xy"), ly = b.column("Ly"), press = b.column("Press"), pxy = b.column("Pxy");
    const char* names[3][3] = {{"Pxx", "Pxy", "Pxz"}, {"Pxy", "Pyy", "Pyz"}, {"Pxz", "Pyz", "Pzz"}};
    int tensor[3][3];
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) tensor[a][c] = b.column(names[a][c]);
    out.has_energy = out.has_energy && e >= 0;
    out.has_xy = out.has_xy && xy >= 0;
    out.has_pxy = out.has_pxy && pxy >= 0;
    out.has_press = out.has_press && press >= 0;
    out.has_tensor = out.has_tensor && tensor[0][0] >= 0 && tensor[1][1] >= 0 && tensor[2][2] >= 0 &&
                     tensor[0][1] >= 0 && tensor[0][2] >= 0 && tensor[1][2] >= 0;
    for (std::size_t r = 0; r < b.rows.size(); ++r) {
      const auto& row = b.rows[r];
      const double step = row[0];
      if (step != std::floor(step))
        io::text_io::fail(file, b.row_line[r], fmt::format("Step {} is not an integer", step));
      if (!out.samples.empty() && static_cast<std::int64_t>(step) <= out.samples.back().step) continue;  // repeated
      RawSample s;
      s.step = static_cast<std::int64_t>(step);
      const auto at = [&](int c) { return c >= 0 ? row[static_cast<std::size_t>(c)] : kNaN; };
      s.energy = at(e);
      s.xy = at(xy);
      s.ly = at(ly);
      s.press = at(press);
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) s.p[a][c] = at(tensor[a][c]);
      if (pxy >= 0) s.p[0][1] = s.p[1][0] = at(pxy);
      out.samples.push_back(s);
    }
  }
  return out;
}

std::vector<RawSample> print_series(const io::PrintSeries& p, const fs::path& file, std::vector<std::string>& notes) {
  const std::size_t start = last_chain_start(p.step.size(), [&](std::size_t i) { return p.step[i]; });
  if (start > 0)
    notes.push_back(fmt::format("'{}': rows before line {} are not used: the step goes back there (reset_timestep)",
                                file.string(), p.line[start]));
  std::vector<RawSample> out;
  for (std::size_t i = start; i < p.step.size(); ++i) {
    if (!out.empty() && p.step[i] <= out.back().step) continue;  // repeated at a run boundary
    RawSample s;
    s.step = p.step[i];
    s.energy = p.value[i];
    out.push_back(s);
  }
  return out;
}

// Unwraps a tilt across LAMMPS's flips (which change xy by +-L): the change
// from the previous value taken modulo L closest to `expected`.
double unwrap_tilt(double previous_raw, double previous_continuous, double raw, double L, double expected) {
  const double change = raw - previous_raw;
  return previous_continuous + change - L * std::nearbyint((change - expected) / L);
}

double restitution_damping(double e) {
  // eta = sqrt(2 m k_s / (1 + (pi / ln(1/e))^2)) with m = k_s = 1 (docs/physics.md); 0 for e = 1.
  if (e >= 1) return 0.0;
  const double q = std::numbers::pi / std::log(1.0 / e);
  return std::sqrt(2.0 / (1.0 + q * q));
}

template <int D>
double volume_fraction_of(const std::vector<double>& radius, double L) {
  double v = 0;
  for (double r : radius) v += D == 3 ? 4.0 / 3.0 * std::numbers::pi * r * r * r : std::numbers::pi * r * r;
  return v / std::pow(L, D);
}

std::string describe_file(const fs::path& p) { return fs::absolute(p).lexically_normal().string(); }

}  // namespace

LammpsImportSummary import_lammps(const LammpsImportOptions& o) {
  LammpsImportSummary sum;
  std::vector<std::string>& notes = sum.notes;
  // ---- options
  if (o.velocities != "remap-v" && o.velocities != "sllod" && o.velocities != "remap-x" && o.velocities != "nonaffine")
    throw ConfigError(fmt::format("--velocities {}: must be remap-v, sllod, remap-x or nonaffine", o.velocities));
  if (o.energy_per_atom != "auto" && o.energy_per_atom != "yes" && o.energy_per_atom != "no")
    throw ConfigError(fmt::format("--energy-per-atom {}: must be auto, yes or no", o.energy_per_atom));
  if (o.dimension != 0 && o.dimension != 2 && o.dimension != 3)
    throw ConfigError(fmt::format("--dimension {}: must be 2 or 3", o.dimension));
  const double time_unit = positive(o.time_unit, "--time-unit");
  if (o.rate && !std::isfinite(*o.rate)) throw ConfigError(fmt::format("--rate {}: must be finite", *o.rate));
  if (o.timestep) positive(*o.timestep, "--timestep");
  if (!(o.restitution > 0 && o.restitution <= 1))
    throw ConfigError(fmt::format("--restitution {}: must be in (0, 1]", o.restitution));
  if (!(std::isfinite(o.steady_strain) && o.steady_strain >= 0))
    throw ConfigError(fmt::format("--steady-strain {}: must be finite and >= 0", o.steady_strain));
  io::refuse_clashes({{o.output, "-o"}}, {{o.dump, "the dump"}, {o.log, "--log"}, {o.series, "--series"}});
  std::error_code ec;
  if (fs::exists(o.output, ec) && !o.overwrite)
    throw io::IoError(fmt::format("'{}' exists; pass --overwrite to replace it", o.output.string()));
  if (!fs::exists(o.dump, ec)) throw io::IoError(fmt::format("{}: no such file (the LAMMPS dump)", o.dump.string()));

  // ---- the log and the series
  std::optional<io::LammpsLog> log;
  if (!o.log.empty()) log = io::read_lammps_log(o.log);
  std::optional<io::PrintSeries> printed;
  if (!o.series.empty()) printed = io::read_fix_print(o.series);
  const int d = o.dimension ? o.dimension : log && log->dimension ? *log->dimension : dump_dimension(o.dump);
  io::text_io::check_dimension(o.dump, d);
  if (log && log->units && *log->units != "lj")
    notes.push_back(fmt::format("the log's units are '{}': --length-unit, --time-unit and --energy-unit convert them",
                                *log->units));

  // ---- the first frame: the particles and the box
  io::LammpsDumpReader reader(o.dump, d);
  io::DumpFrame frame;
  if (!reader.next(frame)) io::text_io::fail(o.dump, 0, "no frames: expected 'ITEM: TIMESTEP' (a LAMMPS text dump)");
  const std::int64_t n = static_cast<std::int64_t>(frame.id.size());
  double length_unit = 1;
  if (o.length_unit == "small-diameter") {
    length_unit = 2 * *std::min_element(frame.radius.begin(), frame.radius.end());
  } else {
    const auto v = io::text_io::parse_real(o.length_unit);
    if (!v)
      throw ConfigError(fmt::format("--length-unit {}: must be a positive number or small-diameter", o.length_unit));
    length_unit = positive(*v, "--length-unit");
  }
  const double energy_unit = o.energy_unit > 0 ? o.energy_unit : length_unit * length_unit;
  if (o.energy_unit < 0 || !std::isfinite(o.energy_unit)) positive(o.energy_unit, "--energy-unit");
  const double stress_unit = energy_unit / std::pow(length_unit, d);
  const double L_dump = frame.length[0];
  const auto check_box = [&](const io::DumpFrame& f) {
    for (int a = 0; a < d; ++a)
      if (std::abs(f.length[a] - L_dump) > 1e-12 * L_dump)
        io::text_io::fail(
            o.dump, f.line,
            fmt::format("frame at step {}: the box is {} along {}, {} along x: granflow needs a {} box of "
                        "one side length (a {} only tilted in xy)",
                        f.step, f.length[a], "xyz"[a], L_dump, d == 3 ? "cubic" : "square",
                        d == 3 ? "cube" : "square"));
  };
  check_box(frame);
  const double L = L_dump / length_unit;
  std::vector<double> radius(frame.radius);
  for (double& r : radius) r /= length_unit;
  const std::vector<double> dump_radius = frame.radius;
  const std::vector<int> species = io::text_io::species_from_radius(radius, o.dump);
  const double r_small = *std::min_element(radius.begin(), radius.end());
  const double r_large = *std::max_element(radius.begin(), radius.end());
  if (std::abs(r_small - 0.5) > 1e-9)
    notes.push_back(
        fmt::format("the small radius is {:.6g} code lengths, not 0.5 (2 R_S = 1): pass --length-unit "
                    "small-diameter to make the small diameter the unit",
                    r_small));

  // ---- rate and time step
  std::optional<double> rate = o.rate;
  std::string rate_source = "--rate";
  if (!rate && log && log->erate) {
    rate = *log->erate;
    rate_source = fmt::format("'{}':{} (fix deform xy erate)", o.log.string(), log->erate_line);
  }
  std::optional<double> dt = o.timestep;
  std::string dt_source = "--timestep";
  if (!dt && log && log->timestep) {
    dt = *log->timestep;
    dt_source = fmt::format("the timestep command in '{}'", o.log.string());
  }
  const bool lab = o.velocities != "nonaffine";
  if (lab && !rate)
    throw ConfigError(
        fmt::format("'{}': the shear rate is unknown, and lab-frame velocities need it: pass --rate "
                    "(gammadot in the dump's 1/time) or --log with a fix deform xy erate command (or "
                    "--velocities nonaffine)",
                    o.dump.string()));
  if (rate && *rate < 0)
    throw ConfigError(fmt::format("shear rate {} ({}) is negative: granflow shears along +x", *rate, rate_source));
  const double gammadot = rate ? *rate * time_unit : kNaN;  // per code time
  std::vector<std::string> unknown;
  if (!dt) unknown.emplace_back("time (no --timestep and no log timestep: time is NaN)");
  if (!rate) unknown.emplace_back("shear rate (shear.rate is stored as 0)");

  // ---- the series (dump units -> code units)
  std::vector<RawSample> raw;
  std::string series_source;
  bool per_atom = false;
  const bool log_normalised = log && log->normalised();
  if (printed) {
    raw = print_series(*printed, o.series, notes);
    per_atom = o.energy_per_atom == "yes" || (o.energy_per_atom == "auto" && log_normalised);
    series_source = fmt::format("potential energy: the fix print file '{}' (steps {} to {}){}", o.series.string(),
                                raw.front().step, raw.back().step, per_atom ? ", per atom, times N" : "");
    if (log) {  // the rest from the log at the same steps
      const LogSeries ls = log_series(*log, o.log, o.energy_column, false, notes);
      std::map<std::int64_t, const RawSample*> by_step;
      for (const RawSample& s : ls.samples) by_step[s.step] = &s;
      for (RawSample& s : raw)
        if (auto it = by_step.find(s.step); it != by_step.end()) {
          const double e = s.energy;
          s = *it->second;
          s.energy = e;
        }
      series_source += fmt::format("; strain, pressure and stress from the log's {} at the same steps", ls.blocks);
    }
  } else if (log) {
    const LogSeries ls = log_series(*log, o.log, o.energy_column, true, notes);
    raw = ls.samples;
    per_atom = o.energy_per_atom == "yes" || (o.energy_per_atom == "auto" && log_normalised);
    series_source = fmt::format(
        "the thermo log '{}', {}: {} as potential_energy{}, -Pxy as shear_stress, Press as "
        "pressure, Xy / Ly as strain",
        o.log.string(), ls.blocks, o.energy_column, per_atom ? " (normalised output, times N)" : "");
  }
  const auto code_time = [&](std::int64_t step) { return dt ? double(step) * *dt / time_unit : kNaN; };
  bool series_xy = !raw.empty(), series_pxy = !raw.empty(), series_press = !raw.empty(), series_tensor = !raw.empty();
  for (const RawSample& s : raw) {
    series_xy = series_xy && std::isfinite(s.xy);
    series_pxy = series_pxy && std::isfinite(s.p[0][1]);
    series_press = series_press && std::isfinite(s.press);
    for (int a = 0; a < d; ++a)
      for (int c = 0; c < d; ++c) series_tensor = series_tensor && std::isfinite(s.p[a][c]);
  }
  if (raw.empty())
    unknown.emplace_back("the energy series (no --log or --series: /granflow/series is empty)");
  else {
    if (!series_pxy) unknown.emplace_back("series shear_stress (no Pxy column)");
    if (!series_press) unknown.emplace_back("series pressure (no Press column)");
    if (!series_tensor) unknown.emplace_back("series pressure_tensor (no Pxx ... Pyz columns)");
    if (!series_xy && !(rate && dt)) unknown.emplace_back("series strain (no Xy column, no rate and time step)");
  }
  unknown.emplace_back("kinetic_energy (LAMMPS's KinEng is of lab-frame velocities)");
  unknown.emplace_back("coordination, coordination_no_rattlers");
  unknown.emplace_back("frame pressure, shear_stress and pressure tensors");

  // Frame 0's continuous tilt and strain anchor the series.
  const double xy0 = frame.xy;
  const double strain_shift = o.initial_strain ? *o.initial_strain - xy0 / L_dump : 0.0;
  std::vector<io::Sample> samples;
  samples.reserve(raw.size());
  {
    double prev_raw = 0, prev_cont = 0;
    std::vector<double> cont(raw.size(), kNaN);
    for (std::size_t i = 0; i < raw.size() && series_xy; ++i) {
      const double Lx = L_dump;
      const double expected = i == 0 || !(rate && dt) ? 0.0 : *rate * Lx * *dt * double(raw[i].step - raw[i - 1].step);
      cont[i] = i == 0 ? raw[i].xy : unwrap_tilt(prev_raw, prev_cont, raw[i].xy, Lx, expected);
      prev_raw = raw[i].xy;
      prev_cont = cont[i];
    }
    if (series_xy) {  // the same flips as frame 0: align at the sample nearest to its step
      std::size_t near = 0;
      for (std::size_t i = 1; i < raw.size(); ++i)
        if (std::llabs(raw[i].step - frame.step) < std::llabs(raw[near].step - frame.step)) near = i;
      const double expected = rate && dt ? *rate * L_dump * *dt * double(frame.step - raw[near].step) : 0.0;
      const double k = std::nearbyint((xy0 - cont[near] - expected) / L_dump);
      for (double& c : cont) c += k * L_dump;
    }
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const RawSample& r = raw[i];
      io::Sample s;
      s.step = r.step;
      s.time = code_time(r.step);
      if (series_xy)
        s.strain = cont[i] / (std::isfinite(r.ly) ? r.ly : L_dump) + strain_shift;
      else if (rate && dt)
        s.strain = xy0 / L_dump + strain_shift + *rate * *dt * double(r.step - frame.step);
      else
        s.strain = kNaN;
      s.observables.potential_energy = r.energy * (per_atom ? double(n) : 1.0) / energy_unit;
      s.observables.kinetic_energy = kNaN;
      s.observables.pressure = r.press / stress_unit;
      s.observables.shear_stress = -r.p[0][1] / stress_unit;
      s.observables.coordination = kNaN;
      s.observables.coordination_no_rattlers = kNaN;
      s.observables.pressure_tensor.assign(static_cast<std::size_t>(d * d), kNaN);
      for (int a = 0; a < d; ++a)
        for (int c = 0; c < d; ++c)
          s.observables.pressure_tensor[static_cast<std::size_t>(a * d + c)] = r.p[a][c] / stress_unit;
      samples.push_back(std::move(s));
    }
  }
  std::map<std::int64_t, double> energy_at;
  for (const io::Sample& s : samples) energy_at[s.step] = s.observables.potential_energy;

  // ---- every frame checked, and its strain found, before anything is written
  std::vector<double> frame_strain;
  {
    io::LammpsDumpReader check(o.dump, d);
    io::DumpFrame g;
    check.next(g);  // the first frame, read above
    double prev_raw = g.xy, prev_cont = g.xy;
    std::int64_t prev_step = g.step, interval = 0;
    frame_strain.push_back(g.xy / g.length[1] + strain_shift);
    while (check.next(g)) {
      check_box(g);
      if (g.step <= prev_step)
        io::text_io::fail(o.dump, g.line,
                          fmt::format("frame {} has step {}, not after the previous frame's {}: a frame is "
                                      "repeated or out of order",
                                      check.frames_read(), g.step, prev_step));
      if (g.radius != dump_radius)
        io::text_io::fail(o.dump, g.line, fmt::format("the radii at step {} differ from the first frame's", g.step));
      // Frames of one dump come every N steps: a gap of 2N, 3N, ... is a
      // missing frame (another gap, such as a last frame written at the
      // end of a run, is not).
      const std::int64_t gap = g.step - prev_step;
      if (check.frames_read() == 2)
        interval = gap;
      else if (gap > interval && gap % interval == 0 && !o.allow_gaps)
        io::text_io::fail(o.dump, g.line,
                          fmt::format("frame {} is at step {}, {} steps after the previous frame, but the "
                                      "frames before came every {} steps: a frame is missing (pass "
                                      "--allow-gaps to import it anyway)",
                                      check.frames_read(), g.step, g.step - prev_step, interval));
      const double expected = rate && dt ? *rate * L_dump * *dt * double(g.step - prev_step) : 0.0;
      prev_cont = unwrap_tilt(prev_raw, prev_cont, g.xy, L_dump, expected);
      prev_raw = g.xy;
      prev_step = g.step;
      frame_strain.push_back(prev_cont / g.length[1] + strain_shift);
    }
  }

  // ---- the header
  Config config;
  config.system.dimension = d;
  config.system.particles = n;
  config.system.volume_fraction = d == 3 ? volume_fraction_of<3>(radius, L) : volume_fraction_of<2>(radius, L);
  config.system.size_ratio = r_large / r_small;
  config.system.initial = describe_file(o.dump);
  config.contact.restitution = o.restitution;
  const double t0 = restitution_damping(o.restitution);  // eta / k_s
  config.shear.rate = rate ? gammadot * t0 : 0.0;
  config.shear.scheme = o.velocities == "remap-x" ? ShearScheme::affine_remap : ShearScheme::sllod;
  config.md.dt = dt ? *dt / time_unit : 0.0;
  config.output.steady_strain = o.steady_strain;
  config.shear.strain = std::max(0.0, frame_strain.back());  // the strain the dump reaches
  if (!(config.system.volume_fraction > 0 && config.system.volume_fraction < 1))
    io::text_io::fail(o.dump, frame.line,
                      fmt::format("the volume fraction of the particles in the box is {:.6g}, not in "
                                  "(0, 1): check --length-unit and the radius column",
                                  config.system.volume_fraction));
  io::RunHeader header;
  header.dimension = d;
  header.contents = io::RunContents::md();
  header.box_length = L;
  header.species = species;
  header.radius = radius;
  header.mode = "md";
  header.provenance = io::provenance(o.command_line, 1);
  auto& p = header.provenance;
  p.emplace_back("imported_from", "lammps");
  p.emplace_back("import_dump", describe_file(o.dump));
  p.emplace_back("import_dump_sha256", io::sha256_of_file(o.dump));
  if (log) {
    p.emplace_back("import_log", describe_file(o.log));
    p.emplace_back("import_log_sha256", io::sha256_of_file(o.log));
  }
  if (printed) {
    p.emplace_back("import_series", describe_file(o.series));
    p.emplace_back("import_series_sha256", io::sha256_of_file(o.series));
  }
  p.emplace_back("lammps_version", log ? (log->version.empty() ? "unknown (no version line in the log)" : log->version)
                                       : "unknown (no log)");
  p.emplace_back(
      "import_units",
      fmt::format("granflow's units in the dump's: length (2 R_S) {:.17g}, time (sqrt(m/k_s)) {:.17g}, energy "
                  "(k_s (2 R_S)^2) {:.17g}, stress {:.17g}; positions shifted by the box origin ({:.17g}, {:.17g}, "
                  "{:.17g}); {} and {} columns",
                  length_unit, time_unit, energy_unit, stress_unit, frame.lo[0], frame.lo[1], frame.lo[2],
                  reader.position_columns(), reader.radius_column()));
  const std::string velocity_note =
      lab ? fmt::format(
                "lab-frame velocities ({}): the affine flow gammadot (y - ylo) e_x at each particle's own "
                "dumped y was subtracted, gammadot = {:.17g} per dump time{}",
                o.velocities == "sllod" ? "fix nvt/sllod, lab frame"
                                        : "fix deform remap " + std::string(o.velocities == "remap-v" ? "v" : "x"),
                *rate,
                o.velocities == "remap-x"
                    ? "; with remap x a particle that crossed the y boundary keeps a velocity off by "
                      "gammadot L until collisions relax it"
                    : "")
          : "the dump's velocities are already nonaffine (--velocities nonaffine): stored as they are";
  p.emplace_back("import_velocities", velocity_note);
  p.emplace_back("import_rate", rate ? fmt::format("{:.17g} per dump time, from {}; shear.rate = gammadot t0 with t0 = "
                                                   "eta / k_s of contact.restitution {:g}",
                                                   *rate, rate_source, o.restitution)
                                     : "unknown");
  p.emplace_back("import_timestep", dt ? fmt::format("{:.17g} dump time, from {}", *dt, dt_source) : "unknown");
  p.emplace_back("import_strain",
                 o.initial_strain
                     ? fmt::format("xy tilt / L unwrapped across flips, the first frame's strain set to {:.17g} "
                                   "(--initial-strain)",
                                   *o.initial_strain)
                     : "xy tilt / L unwrapped across flips (a flip changes xy by +-L); flips before the first "
                       "frame are unknown");
  p.emplace_back("import_energy_series", series_source.empty() ? "none" : series_source);
  p.emplace_back("import_unknown", fmt::format("{}", fmt::join(unknown, "; ")));
  header.config_toml = to_toml(config, false);
  (void)config_from_toml(header.config_toml, "the imported config");  // what fssa and the report will read back
  if (lab) notes.push_back("velocities: " + velocity_note);
  if (!series_pxy && !raw.empty())
    notes.push_back("the series has no shear stress: fssa needs it (a thermo log with Pxy, given by --log)");

  // ---- the frames, streamed into the run file
  sum.dimension = d;
  sum.particles = n;
  sum.box_length = L;
  sum.first_step = frame.step;
  io::write_atomically(o.output, [&](const fs::path& tmp) {
    io::RunFileWriter writer = io::RunFileWriter::create(tmp, header, /*overwrite=*/true);
    for (const io::Sample& s : samples) writer.append_sample(s);
    std::size_t index = 0;
    bool first = true;
    do {
      io::Frame out;
      out.step = frame.step;
      out.time = code_time(frame.step);
      out.strain = frame_strain.at(index++);
      out.lees_edwards_offset = folded_offset(frame.xy / length_unit, L);
      out.position.resize(static_cast<std::size_t>(n * d));
      out.velocity.resize(static_cast<std::size_t>(n * d));
      const double speed_unit = length_unit / time_unit;
      const auto place = [&]<int D>() {
        const Box<D> box{L, out.lees_edwards_offset};
        for (std::int64_t i = 0; i < n; ++i) {
          const auto k = static_cast<std::size_t>(i);
          Vec<D> r;
          for (int a = 0; a < D; ++a) r[a] = (frame.position[k * 3 + a] - frame.lo[a]) / length_unit;
          for (int a = 0; a < D; ++a) out.velocity[k * D + a] = frame.velocity[k * 3 + a] / speed_unit;
          if (lab) out.velocity[k * D] -= gammadot * r[1];  // at the particle's own (dumped) y
          r = box.wrap(r);
          for (int a = 0; a < D; ++a) out.position[k * D + a] = r[a];
        }
      };
      if (d == 3)
        place.template operator()<3>();
      else
        place.template operator()<2>();
      const auto e = energy_at.find(frame.step);
      out.observables.potential_energy = e == energy_at.end() ? kNaN : e->second;
      out.observables.kinetic_energy = kNaN;
      out.observables.pressure = out.observables.shear_stress = kNaN;
      out.observables.coordination = out.observables.coordination_no_rattlers = kNaN;
      const auto dd = static_cast<std::size_t>(d * d);
      out.observables.pressure_tensor.assign(dd, kNaN);
      out.observables.pressure_tensor_kinetic.assign(dd, kNaN);
      out.observables.pressure_tensor_elastic.assign(dd, kNaN);
      out.observables.pressure_tensor_damping.assign(dd, kNaN);
      writer.write_frame(out);
      if (first) sum.first_strain = out.strain;
      sum.last_strain = out.strain;
      sum.last_step = frame.step;
      first = false;
    } while (reader.next(frame));
    writer.flush();
    sum.frames = writer.frames_written();
    sum.samples = writer.samples_written();
  });
  return sum;
}

}  // namespace granflow::run
