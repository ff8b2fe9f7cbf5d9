// Typed, validated run configuration. TOML is parsed only here; the rest of
// granflow sees these structs. Every key has a default and a one-line doc.
#pragma once
#include <cstdint>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "contact.hpp"
#include "errors.hpp"
#include "minimisation/minimiser_kind.hpp"
#include "shear_scheme.hpp"

namespace granflow {

// Thrown for any bad configuration input; the message names the key (or
// file) and says what is allowed.
using ConfigError = UsageError;

// The choice keys, parsed once here: the rest of granflow compares these
// enums; the TOML text keeps the names in choice_name.
enum class InitialStrain { continue_count, zero };  // "continue" | "zero"
enum class RelaxMethod { dynamics, minimise };      // "dynamics" | "minimise"
using minimisation::MinimiserKind;                  // minimisation/minimiser_kind.hpp
enum class ToleranceBasis { absolute, relative };   // "absolute" | "relative"
enum class ForceNorm { max_particle, two_norm };    // "max" | "two"

// The TOML name of a choice ("affine-remap" for ShearScheme::affine_remap).
std::string_view choice_name(ShearScheme choice);
std::string_view choice_name(InitialStrain choice);
std::string_view choice_name(RelaxMethod choice);
std::string_view choice_name(MinimiserKind choice);
std::string_view choice_name(ToleranceBasis choice);
std::string_view choice_name(ForceNorm choice);

struct SystemConfig {
  int dimension = 3;              // 2 (disks) or 3 (spheres)
  std::int64_t particles = 4096;  // N, even: N/2 small + N/2 large
  double volume_fraction = 0.66;  // phi
  double size_ratio = 1.4;        // R_L / R_S (R_S = 0.5)
  std::uint64_t seed = 1;
  std::string initial = "random";                                // "random" or a file (xyz, LAMMPS data, granflow .h5)
  InitialStrain initial_strain = InitialStrain::continue_count;  // continue the file's strain, or count from zero

  bool random_start() const { return initial == "random"; }
};

struct ContactConfig {
  double stiffness = 1.0;                       // k_s
  double restitution = 0.7;                     // e in (0, 1]; sets eta
  ContactLawKind law = ContactLawKind::linear;  // "linear" (spring-dashpot) | "hertz" (both times sqrt(zeta R_eff))
};

struct ShearConfig {
  double rate = 2.5e-5;  // gammadot * t0
  double strain = 2.0;   // total strain of the run
  ShearScheme scheme = ShearScheme::sllod;
};

struct MdConfig {
  double dt = 0.0;         // 0 = t_c / 50
  double skin = 0.2;       // pair-list skin (a length; R_S = 0.5)
  std::int64_t steps = 0;  // 0 = derived from shear.strain; else replaces it
};

struct PackingConfig {
  RelaxMethod relax =
      RelaxMethod::dynamics;  // md's random start: dissipative MD or an energy minimum (FIRE); aqs always minimises
  double relax_kinetic_energy = 1e-7;  // stop relaxing when K/N falls below this
  std::int64_t relax_max_steps = 200000;
};

// The energy minimisations both drivers run: md's minimised random start
// (packing.relax = "minimise") and every AQS minimisation.
struct MinimiseConfig {
  double force_tolerance =
      1e-11;  // converged when max_i |F_i| <= this (absolute) or this * mean contact force (relative)
  std::int64_t max_iterations = 1000000;  // iteration budget of one minimisation
};

struct AqsConfig {
  double strain_step = 1e-4;  // dgamma of one AQS step
  double strain = 0.1;        // total strain of the run
  MinimiserKind minimiser = MinimiserKind::fire;
  ToleranceBasis tolerance_kind = ToleranceBasis::absolute;  // minimise.force_tolerance absolute or relative
  ForceNorm force_norm = ForceNorm::max_particle;  // max_i |F_i|, or |F|_2 of the whole vector (LAMMPS's ftol)
  bool refine = false;                             // bisect a step holding an event down to min_strain_step
  double min_strain_step = 1e-7;
  double max_strain_step = 0;         // > 0: the adaptive step (grows up to this on elastic branches); 0 = off
  double event_threshold = 1e-12;     // an energy drop counts as an event above this (code units)
  double moved_threshold = 0.01;      // |nonaffine displacement| above which a particle moved in an event
  double field_min_drop = 0.0;        // events with energy_drop >= this store their displacement field
  std::int64_t snapshot_every = 100;  // AQS steps between frames; 0 = only the last
};

struct OutputConfig {
  std::int64_t sample_every = 100;  // steps between time-series samples
  std::int64_t rattler_every = 0;   // steps between samples of Z without rattlers; 0 = at frames only
  double snapshot_every = 0.0;      // strain between frames; 0 = only the last frame
  double checkpoint_every = 600.0;  // wall seconds between checkpoints; 0 = only on a signal and at the end
  double steady_strain = 1.0;       // statistics use gamma > this
};

struct Config {
  SystemConfig system;
  ContactConfig contact;
  ShearConfig shear;
  MdConfig md;
  PackingConfig packing;
  MinimiseConfig minimise;
  AqsConfig aqs;
  OutputConfig output;
};

// Defaults, then FILE (if given), then each "key=value" of `overrides`
// (value in TOML syntax). Unknown keys, wrong types and out-of-range values
// throw ConfigError naming the key. `file` may be empty.
// `given`, when not null, receives the dotted names of the keys the file and
// the overrides set (what the user chose, as against the defaults).
Config load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                   std::set<std::string>* given = nullptr);

// The full config as TOML; with_docs adds a comment line above every key
// giving its meaning and allowed values.
std::string to_toml(const Config& config, bool with_docs);

// Parses TOML text produced by to_toml (e.g. stored in a run file). A key
// renamed since (aqs.force_tolerance, now minimise.force_tolerance) is read
// under its new name, and "old -> new" appended to `renamed` when given;
// user input (load_config) refuses old names, naming the new one.
Config config_from_toml(const std::string& text, const std::string& origin,
                        std::vector<std::string>* renamed = nullptr);

// Dotted names of the keys whose values differ between a and b.
std::vector<std::string> differing_keys(const Config& a, const Config& b);

}  // namespace granflow
