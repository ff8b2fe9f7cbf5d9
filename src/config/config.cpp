// Configuration: one registry of keys drives printing, parsing, --set
// overrides and diffing, so a key is added in exactly one place.
#include "config/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <variant>

namespace granflow {
namespace {

enum class Type { integer, floating, string, boolean };

// A key's value while it travels between TOML and the structs. Integers
// are 64-bit signed because that is what TOML can hold.
using Value = std::variant<std::int64_t, double, std::string, bool>;

struct Key {
  std::string_view name;  // dotted: "section.key"
  Type type;
  std::string_view doc;      // meaning, for --print-config
  std::string_view allowed;  // completes "must be ...", in docs and errors
  bool (*valid)(const Value&);
  Value (*get)(const Config&);
  void (*set)(Config&, const Value&);
};

std::int64_t as_int(const Value& v) { return std::get<std::int64_t>(v); }
double as_float(const Value& v) { return std::get<double>(v); }
const std::string& as_string(const Value& v) { return std::get<std::string>(v); }
bool as_bool(const Value& v) { return std::get<bool>(v); }

// The TOML names of each choice enum, indexed by its value.
template <class E>
struct ChoiceNames;
template <>
struct ChoiceNames<ShearScheme> {
  static constexpr std::array<std::string_view, 2> names = {"sllod", "affine-remap"};
};
template <>
struct ChoiceNames<ContactLawKind> {
  static constexpr std::array<std::string_view, 2> names = {"linear", "hertz"};
};
template <>
struct ChoiceNames<InitialStrain> {
  static constexpr std::array<std::string_view, 2> names = {"continue", "zero"};
};
template <>
struct ChoiceNames<RelaxMethod> {
  static constexpr std::array<std::string_view, 2> names = {"dynamics", "minimise"};
};
template <>
struct ChoiceNames<MinimiserKind> {
  static constexpr auto names = minimisation::kMinimiserNames;
};
template <>
struct ChoiceNames<ToleranceBasis> {
  static constexpr std::array<std::string_view, 2> names = {"absolute", "relative"};
};
template <>
struct ChoiceNames<ForceNorm> {
  static constexpr std::array<std::string_view, 2> names = {"max", "two"};
};

template <class E>
std::optional<E> parse_choice(const Value& v) {
  const auto& names = ChoiceNames<E>::names;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == as_string(v)) return static_cast<E>(i);
  return std::nullopt;
}

template <class E>
Value choice_value(E choice) {
  return std::string(ChoiceNames<E>::names[static_cast<std::size_t>(choice)]);
}

// The registry, in the order keys are printed.
const std::vector<Key>& registry() {
  static const std::vector<Key> keys = {
      {.name = "system.dimension",
       .type = Type::integer,
       .doc = "spatial dimension: 2 = disks, 3 = spheres",
       .allowed = "2 or 3",
       .valid = [](const Value& v) { return as_int(v) == 2 || as_int(v) == 3; },
       .get = [](const Config& c) -> Value { return std::int64_t{c.system.dimension}; },
       .set = [](Config& c, const Value& v) { c.system.dimension = static_cast<int>(as_int(v)); }},
      {.name = "system.particles",
       .type = Type::integer,
       .doc = "number of particles N: N/2 small (radius R_S = 0.5) and N/2 large",
       .allowed = "an even integer in [4, 2147483646]",
       .valid = [](const Value& v) { return as_int(v) >= 4 && as_int(v) <= 2147483646 && as_int(v) % 2 == 0; },
       .get = [](const Config& c) -> Value { return c.system.particles; },
       .set = [](Config& c, const Value& v) { c.system.particles = as_int(v); }},
      {.name = "system.volume_fraction",
       .type = Type::floating,
       .doc = "volume (area in 2D) fraction phi; whether it can be packed is checked later by the engine",
       .allowed = "in (0, 1)",
       .valid = [](const Value& v) { return as_float(v) > 0 && as_float(v) < 1; },
       .get = [](const Config& c) -> Value { return c.system.volume_fraction; },
       .set = [](Config& c, const Value& v) { c.system.volume_fraction = as_float(v); }},
      {.name = "system.size_ratio",
       .type = Type::floating,
       .doc = "radius ratio R_L/R_S of large to small particles",
       .allowed = ">= 1",
       .valid = [](const Value& v) { return as_float(v) >= 1; },
       .get = [](const Config& c) -> Value { return c.system.size_ratio; },
       .set = [](Config& c, const Value& v) { c.system.size_ratio = as_float(v); }},
      // Stored as uint64 but read from TOML's int64, so 0 .. 2^63-1 round-trips.
      {.name = "system.seed",
       .type = Type::integer,
       .doc = "random seed for the initial positions (used when initial = \"random\")",
       .allowed = "an integer >= 0",
       .valid = [](const Value& v) { return as_int(v) >= 0; },
       .get = [](const Config& c) -> Value { return static_cast<std::int64_t>(c.system.seed); },
       .set = [](Config& c, const Value& v) { c.system.seed = static_cast<std::uint64_t>(as_int(v)); }},
      {.name = "system.initial",
       .type = Type::string,
       .doc = "initial state: \"random\" positions, or a file: extended XYZ (OVITO columns "
              "species,pos,velo,radius + Lattice), LAMMPS data (atom_style sphere, Velocities "
              "section; xy tilt = Lees-Edwards offset) or a granflow run/checkpoint .h5 (last frame); "
              "a file decides system.dimension (a .h5 file), particles, volume_fraction and size_ratio: "
              "left unset they take the file's values, given they must agree with it",
       .allowed = "\"random\" or a file path",
       .valid = [](const Value& v) { return !as_string(v).empty(); },
       .get = [](const Config& c) -> Value { return c.system.initial; },
       .set = [](Config& c, const Value& v) { c.system.initial = as_string(v); }},

      {.name = "system.initial_strain",
       .type = Type::string,
       .doc = "strain of a run started from a file: \"continue\" the file's (its offset and strain agree, and "
              "output.steady_strain counts from the file's start) or start the count from \"zero\" on purpose",
       .allowed = "\"continue\" or \"zero\"",
       .valid = [](const Value& v) { return parse_choice<InitialStrain>(v).has_value(); },
       .get = [](const Config& c) { return choice_value(c.system.initial_strain); },
       .set = [](Config& c, const Value& v) { c.system.initial_strain = *parse_choice<InitialStrain>(v); }},
      {.name = "contact.stiffness",
       .type = Type::floating,
       .doc = "contact spring stiffness k_s (reduced units use 1)",
       .allowed = "> 0",
       .valid = [](const Value& v) { return as_float(v) > 0; },
       .get = [](const Config& c) -> Value { return c.contact.stiffness; },
       .set = [](Config& c, const Value& v) { c.contact.stiffness = as_float(v); }},
      {.name = "contact.restitution",
       .type = Type::floating,
       .doc = "coefficient of restitution e; sets the dashpot damping eta",
       .allowed = "in (0, 1]",
       .valid = [](const Value& v) { return as_float(v) > 0 && as_float(v) <= 1; },
       .get = [](const Config& c) -> Value { return c.contact.restitution; },
       .set = [](Config& c, const Value& v) { c.contact.restitution = as_float(v); }},
      {.name = "contact.law",
       .type = Type::string,
       .doc = "normal contact law: \"linear\" spring-dashpot (k_s zeta - eta v_n) or \"hertz\", the same spring "
              "and dashpot times sqrt(zeta R_eff), R_eff = R_i R_j/(R_i + R_j) (LAMMPS's gran/hertz/history without "
              "friction; energy 2/5 k_s sqrt(R_eff) zeta^(5/2)); used by md and by the minimisers",
       .allowed = "\"linear\" or \"hertz\"",
       .valid = [](const Value& v) { return parse_choice<ContactLawKind>(v).has_value(); },
       .get = [](const Config& c) { return choice_value(c.contact.law); },
       .set = [](Config& c, const Value& v) { c.contact.law = *parse_choice<ContactLawKind>(v); }},

      {.name = "shear.rate",
       .type = Type::floating,
       .doc = "shear rate gammadot*t0, with time unit t0 = eta/k_s; 0 = no shear",
       .allowed = ">= 0",
       .valid = [](const Value& v) { return as_float(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.shear.rate; },
       .set = [](Config& c, const Value& v) { c.shear.rate = as_float(v); }},
      {.name = "shear.strain",
       .type = Type::floating,
       .doc = "total shear strain of the run (ignored when md.steps > 0)",
       .allowed = ">= 0",
       .valid = [](const Value& v) { return as_float(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.shear.strain; },
       .set = [](Config& c, const Value& v) { c.shear.strain = as_float(v); }},
      {.name = "shear.scheme",
       .type = Type::string,
       .doc = "\"sllod\" = exact SLLOD equations of motion; \"affine-remap\" = the seed code's "
              "scheme: shift x by dgamma*y every step, no SLLOD term",
       .allowed = "\"sllod\" or \"affine-remap\"",
       .valid = [](const Value& v) { return parse_choice<ShearScheme>(v).has_value(); },
       .get = [](const Config& c) { return choice_value(c.shear.scheme); },
       .set = [](Config& c, const Value& v) { c.shear.scheme = *parse_choice<ShearScheme>(v); }},

      {.name = "md.dt",
       .type = Type::floating,
       .doc = "time step; 0 = t_c/50 (t_c = contact duration); the engine also requires dt <= t_c/10",
       .allowed = ">= 0",
       .valid = [](const Value& v) { return as_float(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.md.dt; },
       .set = [](Config& c, const Value& v) { c.md.dt = as_float(v); }},
      {.name = "md.skin",
       .type = Type::floating,
       .doc = "pair-list skin, an absolute length (R_S = 0.5)",
       .allowed = "> 0",
       .valid = [](const Value& v) { return as_float(v) > 0; },
       .get = [](const Config& c) -> Value { return c.md.skin; },
       .set = [](Config& c, const Value& v) { c.md.skin = as_float(v); }},
      {.name = "md.steps",
       .type = Type::integer,
       .doc = "run length in MD steps; 0 = derived from shear.strain; > 0 replaces shear.strain "
              "(this is how an unsheared run, shear.rate = 0, gets a length)",
       .allowed = "an integer >= 0",
       .valid = [](const Value& v) { return as_int(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.md.steps; },
       .set = [](Config& c, const Value& v) { c.md.steps = as_int(v); }},

      {.name = "packing.relax",
       .type = Type::string,
       .doc = "how md relaxes a random start: \"dynamics\" (dissipative MD at zero strain until "
              "relax_kinetic_energy) or \"minimise\" (an energy minimum by FIRE); aqs always minimises",
       .allowed = "\"dynamics\" or \"minimise\"",
       .valid = [](const Value& v) { return parse_choice<RelaxMethod>(v).has_value(); },
       .get = [](const Config& c) { return choice_value(c.packing.relax); },
       .set = [](Config& c, const Value& v) { c.packing.relax = *parse_choice<RelaxMethod>(v); }},
      {.name = "packing.relax_kinetic_energy",
       .type = Type::floating,
       .doc = "the initial relaxation stops when the kinetic energy per particle K/N falls below this",
       .allowed = "> 0",
       .valid = [](const Value& v) { return as_float(v) > 0; },
       .get = [](const Config& c) -> Value { return c.packing.relax_kinetic_energy; },
       .set = [](Config& c, const Value& v) { c.packing.relax_kinetic_energy = as_float(v); }},
      {.name = "packing.relax_max_steps",
       .type = Type::integer,
       .doc = "maximum number of steps of the initial relaxation",
       .allowed = "an integer > 0",
       .valid = [](const Value& v) { return as_int(v) > 0; },
       .get = [](const Config& c) -> Value { return c.packing.relax_max_steps; },
       .set = [](Config& c, const Value& v) { c.packing.relax_max_steps = as_int(v); }},

      {.name = "minimise.force_tolerance",
       .type = Type::floating,
       .doc = "an energy minimisation (md's minimised start, every AQS step) has converged when max_i |F_i| <= "
              "this (code units k_s length); in AQS, aqs.tolerance_kind and aqs.force_norm can change the test",
       .allowed = "> 0",
       .valid = [](const Value& v) { return as_float(v) > 0 && std::isfinite(as_float(v)); },
       .get = [](const Config& c) -> Value { return c.minimise.force_tolerance; },
       .set = [](Config& c, const Value& v) { c.minimise.force_tolerance = as_float(v); }},
      {.name = "minimise.max_iterations",
       .type = Type::integer,
       .doc = "iteration budget of one minimisation (a step that needs more stops the run)",
       .allowed = "an integer >= 1",
       .valid = [](const Value& v) { return as_int(v) >= 1; },
       .get = [](const Config& c) -> Value { return c.minimise.max_iterations; },
       .set = [](Config& c, const Value& v) { c.minimise.max_iterations = as_int(v); }},

      {.name = "aqs.strain_step",
       .type = Type::floating,
       .doc = "strain increment dgamma of one AQS step (affine map, then energy minimisation)",
       .allowed = "> 0 and <= 1e-2",
       .valid = [](const Value& v) { return as_float(v) > 0 && as_float(v) <= 1e-2; },
       .get = [](const Config& c) -> Value { return c.aqs.strain_step; },
       .set = [](Config& c, const Value& v) { c.aqs.strain_step = as_float(v); }},
      {.name = "aqs.strain",
       .type = Type::floating,
       .doc = "total strain of the AQS run",
       .allowed = "> 0",
       .valid = [](const Value& v) { return as_float(v) > 0; },
       .get = [](const Config& c) -> Value { return c.aqs.strain; },
       .set = [](Config& c, const Value& v) { c.aqs.strain = as_float(v); }},
      {.name = "aqs.minimiser",
       .type = Type::string,
       .doc = "energy minimiser: \"fire\" (FIRE 2.0, fast), \"lbfgs\" (NLopt L-BFGS, fewest force "
              "evaluations), \"gradient-flow\" (CVODE, the steepest-descent path: the reference for avalanches)",
       .allowed = "\"fire\", \"lbfgs\" or \"gradient-flow\"",
       .valid = [](const Value& v) { return parse_choice<MinimiserKind>(v).has_value(); },
       .get = [](const Config& c) { return choice_value(c.aqs.minimiser); },
       .set = [](Config& c, const Value& v) { c.aqs.minimiser = *parse_choice<MinimiserKind>(v); }},
      {.name = "aqs.tolerance_kind",
       .type = Type::string,
       .doc = "minimise.force_tolerance is \"absolute\" or \"relative\" to the mean contact force",
       .allowed = "\"absolute\" or \"relative\"",
       .valid = [](const Value& v) { return parse_choice<ToleranceBasis>(v).has_value(); },
       .get = [](const Config& c) { return choice_value(c.aqs.tolerance_kind); },
       .set = [](Config& c, const Value& v) { c.aqs.tolerance_kind = *parse_choice<ToleranceBasis>(v); }},
      {.name = "aqs.force_norm",
       .type = Type::string,
       .doc = "the norm minimise.force_tolerance bounds: \"max\" = max_i |F_i| (every particle balanced) or \"two\" = "
              "|F|_2 of the whole force vector (LAMMPS's ftol)",
       .allowed = "\"max\" or \"two\"",
       .valid = [](const Value& v) { return parse_choice<ForceNorm>(v).has_value(); },
       .get = [](const Config& c) { return choice_value(c.aqs.force_norm); },
       .set = [](Config& c, const Value& v) { c.aqs.force_norm = *parse_choice<ForceNorm>(v); }},
      {.name = "aqs.refine",
       .type = Type::boolean,
       .doc = "true: bisect a step that holds an energy drop until the drop happens within "
              "min_strain_step (one instability per event); false: events at the step's resolution",
       .allowed = "true or false",
       .valid = [](const Value&) { return true; },
       .get = [](const Config& c) -> Value { return c.aqs.refine; },
       .set = [](Config& c, const Value& v) { c.aqs.refine = as_bool(v); }},
      {.name = "aqs.min_strain_step",
       .type = Type::floating,
       .doc = "smallest strain step of the refinement",
       .allowed = "> 0",
       .valid = [](const Value& v) { return as_float(v) > 0; },
       .get = [](const Config& c) -> Value { return c.aqs.min_strain_step; },
       .set = [](Config& c, const Value& v) { c.aqs.min_strain_step = as_float(v); }},
      {.name = "aqs.max_strain_step",
       .type = Type::floating,
       .doc = "0 (default): every minimisation is one aqs.strain_step (or a bisection of it); > 0: the adaptive "
              "step: the step doubles on an elastic branch up to the largest aqs.strain_step * 2^k <= this, "
              "and a move that is not elastic is redone as fixed refined steps (needs aqs.refine = true); "
              "frames, rows and checkpoints stay on the aqs.strain_step grid",
       .allowed = "0 or >= aqs.strain_step (and <= 1e-2)",
       .valid = [](const Value& v) { return as_float(v) >= 0 && as_float(v) <= 1e-2; },
       .get = [](const Config& c) -> Value { return c.aqs.max_strain_step; },
       .set = [](Config& c, const Value& v) { c.aqs.max_strain_step = as_float(v); }},
      {.name = "aqs.event_threshold",
       .type = Type::floating,
       .doc = "a step is an event when its minimised energy falls by more than this (code units k_s length^2)",
       .allowed = ">= 0",
       .valid = [](const Value& v) { return as_float(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.aqs.event_threshold; },
       .set = [](Config& c, const Value& v) { c.aqs.event_threshold = as_float(v); }},
      {.name = "aqs.moved_threshold",
       .type = Type::floating,
       .doc = "a particle moved in an event when its nonaffine displacement exceeds this (length)",
       .allowed = "> 0",
       .valid = [](const Value& v) { return as_float(v) > 0; },
       .get = [](const Config& c) -> Value { return c.aqs.moved_threshold; },
       .set = [](Config& c, const Value& v) { c.aqs.moved_threshold = as_float(v); }},
      {.name = "aqs.field_min_drop",
       .type = Type::floating,
       .doc = "events with energy_drop >= this store their nonaffine displacement field (/granflow/event_fields)",
       .allowed = ">= 0",
       .valid = [](const Value& v) { return as_float(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.aqs.field_min_drop; },
       .set = [](Config& c, const Value& v) { c.aqs.field_min_drop = as_float(v); }},
      {.name = "aqs.snapshot_every",
       .type = Type::integer,
       .doc = "AQS steps between stored frames; 0 = only the last",
       .allowed = "an integer >= 0",
       .valid = [](const Value& v) { return as_int(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.aqs.snapshot_every; },
       .set = [](Config& c, const Value& v) { c.aqs.snapshot_every = as_int(v); }},

      {.name = "output.sample_every",
       .type = Type::integer,
       .doc = "MD steps between time-series samples",
       .allowed = "an integer >= 1",
       .valid = [](const Value& v) { return as_int(v) >= 1; },
       .get = [](const Config& c) -> Value { return c.output.sample_every; },
       .set = [](Config& c, const Value& v) { c.output.sample_every = as_int(v); }},
      {.name = "output.rattler_every",
       .type = Type::integer,
       .doc = "steps between samples of the coordination without rattlers (a pass of its own); "
              "0 = at stored frames only; the series holds NaN at the other samples",
       .allowed = "an integer >= 0",
       .valid = [](const Value& v) { return as_int(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.output.rattler_every; },
       .set = [](Config& c, const Value& v) { c.output.rattler_every = as_int(v); }},
      {.name = "output.snapshot_every",
       .type = Type::floating,
       .doc = "shear strain between stored frames; 0 = store only the last frame",
       .allowed = ">= 0",
       .valid = [](const Value& v) { return as_float(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.output.snapshot_every; },
       .set = [](Config& c, const Value& v) { c.output.snapshot_every = as_float(v); }},
      {.name = "output.checkpoint_every",
       .type = Type::floating,
       .doc = "wall-clock seconds between checkpoints; 0 = only on SIGINT/SIGTERM and at the end",
       .allowed = ">= 0",
       .valid = [](const Value& v) { return as_float(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.output.checkpoint_every; },
       .set = [](Config& c, const Value& v) { c.output.checkpoint_every = as_float(v); }},
      {.name = "output.steady_strain",
       .type = Type::floating,
       .doc = "statistics use only strain gamma > this (the steady state)",
       .allowed = ">= 0",
       .valid = [](const Value& v) { return as_float(v) >= 0; },
       .get = [](const Config& c) -> Value { return c.output.steady_strain; },
       .set = [](Config& c, const Value& v) { c.output.steady_strain = as_float(v); }},
  };
  return keys;
}

std::string_view section_of(std::string_view dotted) { return dotted.substr(0, dotted.find('.')); }
std::string_view leaf_of(std::string_view dotted) { return dotted.substr(dotted.find('.') + 1); }

// Section names in registry order, without repeats.
std::vector<std::string_view> sections() {
  std::vector<std::string_view> out;
  for (const Key& key : registry()) {
    if (std::find(out.begin(), out.end(), section_of(key.name)) == out.end()) out.push_back(section_of(key.name));
  }
  return out;
}

const Key* find_key(std::string_view name) {
  for (const Key& key : registry())
    if (key.name == name) return &key;
  return nullptr;
}

// Keys that moved to another name. User input with an old name is refused,
// naming the new one; a stored config (a run file written before the move)
// is read under the new name, so old run files still resume and analyse.
struct Renamed {
  std::string_view old_name, new_name;
};
constexpr Renamed kRenamed[] = {
    {"aqs.force_tolerance", "minimise.force_tolerance"},
    {"aqs.max_iterations", "minimise.max_iterations"},
};

const Renamed* find_renamed(std::string_view name) {
  for (const Renamed& r : kRenamed)
    if (r.old_name == name) return &r;
  return nullptr;
}

std::string renamed_message(const Renamed& r) {
  return fmt::format("{} is now {} ([minimise] is shared by md and aqs)", r.old_name, r.new_name);
}

// ---- messages -------------------------------------------------------------

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The closest candidate within a couple of typos, or "".
std::string closest(std::string_view name, const std::vector<std::string_view>& candidates) {
  std::string_view best;
  std::size_t best_distance = 3;  // accept at most 2 edits
  for (std::string_view c : candidates) {
    std::size_t d = edit_distance(name, c);
    if (d < best_distance) best = c, best_distance = d;
  }
  return std::string(best);
}

// "; did you mean 'x'?" for a mistyped key or a key put in the wrong
// section (or in none), else "".
std::string key_hint(std::string_view name) {
  std::vector<std::string_view> names;
  for (const Key& key : registry()) names.push_back(key.name);
  std::string guess = closest(name, names);
  if (guess.empty()) {
    for (const Key& key : registry())
      if (leaf_of(key.name) == leaf_of(name)) guess = key.name;
  }
  return guess.empty() ? "" : fmt::format("; did you mean '{}'?", guess);
}

std::string type_noun(Type type) {
  switch (type) {
    case Type::integer:
      return "an integer";
    case Type::floating:
      return "a number";
    case Type::string:
      return "a string";
    case Type::boolean:
      return "true or false";
  }
  return "";
}

std::string node_noun(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

// TOML basic string with the escapes TOML requires.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    unsigned char u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\')
      out += '\\', out += ch;
    else if (ch == '\n')
      out += "\\n";
    else if (ch == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\u{:04X}", u);
    else
      out += ch;
  }
  return out + "\"";
}

// fmt's "{}" is the shortest text that reads back to the same double; the
// ".0" keeps integral values floats when read back ("2" would be an integer).
std::string format_float(double x) {
  std::string s = fmt::format("{}", x);
  if (s.find_first_not_of("-0123456789") == std::string::npos) s += ".0";
  return s;
}

std::string format_value(const Value& value) {
  if (auto* i = std::get_if<std::int64_t>(&value)) return fmt::format("{}", *i);
  if (auto* d = std::get_if<double>(&value)) return format_float(*d);
  if (auto* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  return quote(std::get<std::string>(value));
}

// A node as the user wrote it, shortened to one line for messages.
std::string show(const toml::node& node) {
  if (auto v = node.value_exact<std::int64_t>()) return format_value(*v);
  if (auto v = node.value_exact<double>()) return format_value(*v);
  if (auto v = node.value_exact<std::string>()) return format_value(*v);
  if (auto v = node.value_exact<bool>()) return *v ? "true" : "false";
  if (node.is_array()) return "[...]";
  if (node.is_table()) return "{...}";
  return "<date/time>";
}

// "origin:line" when toml++ knows the line, so file errors point at it.
std::string where(const std::string& origin, const toml::node& node) {
  auto line = node.source().begin.line;
  return line > 0 ? fmt::format("{}:{}", origin, line) : origin;
}

// ---- reading --------------------------------------------------------------

// The node converted to the key's type, or nullopt for a wrong type. An
// integer is accepted for a float key; a float never for an integer key.
std::optional<Value> convert(const toml::node& node, Type type) {
  switch (type) {
    case Type::integer:
      if (auto v = node.value_exact<std::int64_t>()) return Value(*v);
      break;
    case Type::floating:
      if (auto v = node.value_exact<double>()) return Value(*v);
      if (auto v = node.value_exact<std::int64_t>()) return Value(static_cast<double>(*v));
      break;
    case Type::string:
      if (auto v = node.value_exact<std::string>()) return Value(*v);
      break;
    case Type::boolean:
      if (auto v = node.value_exact<bool>()) return Value(*v);
      break;
  }
  return std::nullopt;
}

// Checks one value against its key and stores it; `at` prefixes errors.
void apply(Config& config, const Key& key, const toml::node& node, const std::string& at) {
  std::optional<Value> value = convert(node, key.type);
  if (!value) {
    std::string hint = key.type == Type::string ? " (strings need quotes)" : "";
    throw ConfigError(fmt::format("{}: {} = {}: must be {}, not {}{}", at, key.name, show(node), type_noun(key.type),
                                  node_noun(node), hint));
  }
  if (key.type == Type::floating && !std::isfinite(as_float(*value)))
    throw ConfigError(
        fmt::format("{}: {} = {}: must be finite and {}", at, key.name, format_value(*value), key.allowed));
  if (!key.valid(*value))
    throw ConfigError(fmt::format("{}: {} = {}: must be {}", at, key.name, format_value(*value), key.allowed));
  key.set(config, *value);
}

toml::table parse(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(text, std::string_view(origin));
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: invalid TOML: {}", origin, e.source().begin.line, e.source().begin.column,
                                  e.description()));
  }
}

std::string section_list() {
  std::string out;
  for (std::string_view s : sections()) out += fmt::format("{}[{}]", out.empty() ? "" : ", ", s);
  return out;
}

// Applies every key of a parsed document; anything not in the registry is
// an error rather than silently ignored (a typo would otherwise go unseen).
// Renamed keys are read under their new names when `renamed` is given (a
// stored config), else refused.
void apply_document(Config& config, const toml::table& root, const std::string& origin,
                    std::vector<std::string>* renamed = nullptr, std::set<std::string>* given = nullptr) {
  for (auto&& [section_name, section_node] : root) {
    std::string section(section_name.str());
    const toml::table* table = section_node.as_table();
    if (!table)
      throw ConfigError(fmt::format("{}: top-level {} = {} is not a section; keys belong in one of {}{}",
                                    where(origin, section_node), section, show(section_node), section_list(),
                                    key_hint(section)));
    std::vector<std::string_view> known = sections();
    if (std::find(known.begin(), known.end(), section) == known.end()) {
      std::string guess = closest(section, known);
      throw ConfigError(
          fmt::format("{}: unknown section [{}]{}", where(origin, section_node), section,
                      guess.empty() ? "; sections are " + section_list() : fmt::format("; did you mean [{}]?", guess)));
    }
    for (auto&& [key_name, node] : *table) {
      std::string dotted = section + "." + std::string(key_name.str());
      const Key* key = find_key(dotted);
      if (const Renamed* r = key ? nullptr : find_renamed(dotted)) {
        if (!renamed) throw ConfigError(fmt::format("{}: {}", where(origin, node), renamed_message(*r)));
        renamed->push_back(fmt::format("{} -> {}", r->old_name, r->new_name));
        key = find_key(r->new_name);
      }
      if (!key) throw ConfigError(fmt::format("{}: unknown key '{}'{}", where(origin, node), dotted, key_hint(dotted)));
      apply(config, *key, node, where(origin, node));
      if (given) given->insert(std::string(key->name));
    }
  }
}

std::string trim(std::string_view s) {
  auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

// Keeps an error message on one line even if the text had line breaks.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

// One "section.key=value" override; the value is TOML, parsed on its own.
void apply_override(Config& config, const std::string& text, std::set<std::string>* given) {
  const std::string bad = fmt::format(
      "invalid override '{}': expected section.key=value with a TOML value "
      "(strings need quotes, e.g. system.initial=\"state.xyz\")",
      one_line(text));
  auto eq = text.find('=');
  if (eq == std::string::npos) throw ConfigError(bad);
  std::string name = trim(std::string_view(text).substr(0, eq));
  std::string value_text = trim(std::string_view(text).substr(eq + 1));
  const Key* key = find_key(name);
  if (const Renamed* r = key ? nullptr : find_renamed(name))
    throw ConfigError(fmt::format("--set {}: {}", one_line(text), renamed_message(*r)));
  if (!key)
    throw ConfigError(fmt::format("--set {}: unknown key '{}'{}", one_line(text), one_line(name), key_hint(name)));

  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value_text, std::string_view("--set"));
  } catch (const toml::parse_error&) {
    throw ConfigError(bad);
  }
  // More than one entry means the value smuggled in extra lines.
  if (parsed.size() != 1 || !parsed.contains("value")) throw ConfigError(bad);
  apply(config, *key, *parsed.get("value"), "--set");
  if (given) given->insert(std::string(key->name));
}

std::string read_file(const std::filesystem::path& file) {
  if (std::filesystem::is_directory(file))
    throw ConfigError(fmt::format("cannot read config file '{}': it is a directory", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("cannot open config file '{}': {}", file.string(), std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string_view choice_name(ShearScheme c) { return ChoiceNames<ShearScheme>::names[std::size_t(c)]; }
std::string_view choice_name(InitialStrain c) { return ChoiceNames<InitialStrain>::names[std::size_t(c)]; }
std::string_view choice_name(RelaxMethod c) { return ChoiceNames<RelaxMethod>::names[std::size_t(c)]; }
std::string_view choice_name(MinimiserKind c) { return ChoiceNames<MinimiserKind>::names[std::size_t(c)]; }
std::string_view choice_name(ToleranceBasis c) { return ChoiceNames<ToleranceBasis>::names[std::size_t(c)]; }
std::string_view choice_name(ForceNorm c) { return ChoiceNames<ForceNorm>::names[std::size_t(c)]; }

Config load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                   std::set<std::string>* given) {
  Config config;
  if (!file.empty()) apply_document(config, parse(read_file(file), file.string()), file.string(), nullptr, given);
  for (const std::string& text : overrides) apply_override(config, text, given);
  return config;
}

std::string to_toml(const Config& config, bool with_docs) {
  std::string out;
  if (with_docs) {
    out +=
        "# granflow run configuration (TOML). Every key is shown with its current value;\n"
        "# a config file may give any subset (the rest keep their defaults), and\n"
        "# --set section.key=value changes one key (TOML value: quote strings).\n"
        "# Units: small radius R_S = 0.5, time t0 = eta/k_s.\n";
  }
  std::string_view section;
  for (const Key& key : registry()) {
    if (section_of(key.name) != section) {
      section = section_of(key.name);
      out += fmt::format("{}[{}]\n", out.empty() ? "" : "\n", section);
    }
    if (with_docs) out += fmt::format("# {}. Must be {}\n", key.doc, key.allowed);
    out += fmt::format("{} = {}\n", leaf_of(key.name), format_value(key.get(config)));
  }
  return out;
}

Config config_from_toml(const std::string& text, const std::string& origin, std::vector<std::string>* renamed) {
  std::vector<std::string> ignored;
  Config config;
  apply_document(config, parse(text, origin), origin, renamed ? renamed : &ignored);
  return config;
}

std::vector<std::string> differing_keys(const Config& a, const Config& b) {
  std::vector<std::string> out;
  for (const Key& key : registry())
    if (key.get(a) != key.get(b)) out.emplace_back(key.name);
  return out;
}

}  // namespace granflow
