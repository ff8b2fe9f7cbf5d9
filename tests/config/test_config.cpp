// Tests for the configuration layer: defaults, printing, parsing, --set
// overrides, validation messages and diffing.
#include "config/config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

namespace granflow {
namespace {

// Field-by-field comparison written out independently of the registry, so a
// key missing from the registry shows up here.
void expect_same(const Config& a, const Config& b) {
  EXPECT_EQ(a.system.dimension, b.system.dimension);
  EXPECT_EQ(a.system.particles, b.system.particles);
  EXPECT_EQ(a.system.volume_fraction, b.system.volume_fraction);
  EXPECT_EQ(a.system.size_ratio, b.system.size_ratio);
  EXPECT_EQ(a.system.seed, b.system.seed);
  EXPECT_EQ(a.system.initial, b.system.initial);
  EXPECT_EQ(a.contact.stiffness, b.contact.stiffness);
  EXPECT_EQ(a.contact.restitution, b.contact.restitution);
  EXPECT_EQ(a.contact.law, b.contact.law);
  EXPECT_EQ(a.shear.rate, b.shear.rate);
  EXPECT_EQ(a.shear.strain, b.shear.strain);
  EXPECT_EQ(a.shear.scheme, b.shear.scheme);
  EXPECT_EQ(a.md.dt, b.md.dt);
  EXPECT_EQ(a.md.skin, b.md.skin);
  EXPECT_EQ(a.md.steps, b.md.steps);
  EXPECT_EQ(a.packing.relax_kinetic_energy, b.packing.relax_kinetic_energy);
  EXPECT_EQ(a.packing.relax_max_steps, b.packing.relax_max_steps);
  EXPECT_EQ(a.output.sample_every, b.output.sample_every);
  EXPECT_EQ(a.output.rattler_every, b.output.rattler_every);
  EXPECT_EQ(a.packing.relax, b.packing.relax);
  EXPECT_EQ(a.aqs.strain_step, b.aqs.strain_step);
  EXPECT_EQ(a.aqs.strain, b.aqs.strain);
  EXPECT_EQ(a.aqs.minimiser, b.aqs.minimiser);
  EXPECT_EQ(a.minimise.force_tolerance, b.minimise.force_tolerance);
  EXPECT_EQ(a.aqs.tolerance_kind, b.aqs.tolerance_kind);
  EXPECT_EQ(a.aqs.force_norm, b.aqs.force_norm);
  EXPECT_EQ(a.minimise.max_iterations, b.minimise.max_iterations);
  EXPECT_EQ(a.aqs.refine, b.aqs.refine);
  EXPECT_EQ(a.aqs.min_strain_step, b.aqs.min_strain_step);
  EXPECT_EQ(a.aqs.max_strain_step, b.aqs.max_strain_step);
  EXPECT_EQ(a.aqs.event_threshold, b.aqs.event_threshold);
  EXPECT_EQ(a.aqs.moved_threshold, b.aqs.moved_threshold);
  EXPECT_EQ(a.aqs.field_min_drop, b.aqs.field_min_drop);
  EXPECT_EQ(a.aqs.snapshot_every, b.aqs.snapshot_every);
  EXPECT_EQ(a.system.initial_strain, b.system.initial_strain);
  EXPECT_EQ(a.output.snapshot_every, b.output.snapshot_every);
  EXPECT_EQ(a.output.checkpoint_every, b.output.checkpoint_every);
  EXPECT_EQ(a.output.steady_strain, b.output.steady_strain);
}

const std::vector<std::string> kAllKeys = {"system.dimension",
                                           "system.particles",
                                           "system.volume_fraction",
                                           "system.size_ratio",
                                           "system.seed",
                                           "system.initial",
                                           "system.initial_strain",
                                           "contact.stiffness",
                                           "contact.restitution",
                                           "contact.law",
                                           "shear.rate",
                                           "shear.strain",
                                           "shear.scheme",
                                           "md.dt",
                                           "md.skin",
                                           "md.steps",
                                           "packing.relax",
                                           "packing.relax_kinetic_energy",
                                           "packing.relax_max_steps",
                                           "minimise.force_tolerance",
                                           "minimise.max_iterations",
                                           "aqs.strain_step",
                                           "aqs.strain",
                                           "aqs.minimiser",
                                           "aqs.tolerance_kind",
                                           "aqs.force_norm",
                                           "aqs.refine",
                                           "aqs.min_strain_step",
                                           "aqs.max_strain_step",
                                           "aqs.event_threshold",
                                           "aqs.moved_threshold",
                                           "aqs.field_min_drop",
                                           "aqs.snapshot_every",
                                           "output.sample_every",
                                           "output.rattler_every",
                                           "output.snapshot_every",
                                           "output.checkpoint_every",
                                           "output.steady_strain"};

// Every field differs from its default; floats chosen to need all 17 digits.
Config non_default() {
  Config c;
  c.system.dimension = 2;
  c.system.particles = 1000;
  c.system.volume_fraction = 0.1 + 0.2;
  c.system.size_ratio = 2.0;
  c.system.seed = (std::uint64_t{1} << 62) + 1;  // not representable as a double
  c.system.initial = "runs/dir with \"quotes\" \\ and\ttab/state.xyz";
  c.system.initial_strain = InitialStrain::zero;
  c.contact.stiffness = 1.0 / 3.0;
  c.contact.restitution = 1.0;
  c.contact.law = ContactLawKind::hertz;
  c.shear.rate = 1e-300;
  c.shear.strain = 12.0;
  c.shear.scheme = ShearScheme::affine_remap;
  c.md.dt = 0.0123456789012345678;
  c.md.skin = 0.35;
  c.md.steps = 123456789012;
  c.packing.relax_kinetic_energy = 2.5e-16;
  c.packing.relax_max_steps = 7;
  c.packing.relax = RelaxMethod::minimise;
  c.aqs.strain_step = 3e-5;
  c.aqs.strain = 0.25;
  c.aqs.minimiser = MinimiserKind::lbfgs;
  c.minimise.force_tolerance = 1e-9;
  c.aqs.tolerance_kind = ToleranceBasis::relative;
  c.aqs.force_norm = ForceNorm::two_norm;
  c.minimise.max_iterations = 5000;
  c.aqs.refine = true;
  c.aqs.min_strain_step = 1e-8;
  c.aqs.max_strain_step = 3.0000000000000001e-3;
  c.aqs.event_threshold = 1e-9;
  c.aqs.moved_threshold = 0.05;
  c.aqs.field_min_drop = 1e-4;
  c.aqs.snapshot_every = 7;
  c.output.sample_every = 1;
  c.output.rattler_every = 50;
  c.output.snapshot_every = 0.05;
  c.output.checkpoint_every = 0.0;
  c.output.steady_strain = 1e20;
  return c;
}

// Dotted keys of the "key = value" lines of to_toml output, in order.
std::vector<std::string> printed_keys(const std::string& text) {
  std::vector<std::string> keys;
  std::istringstream in(text);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[')
      section = line.substr(1, line.size() - 2);
    else
      keys.push_back(section + "." + line.substr(0, line.find(" = ")));
  }
  return keys;
}

// The ConfigError message of f(), or a failure if none is thrown.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return "";
}

// A fresh directory per test for config files.
class ConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device random;
    do {
      dir_ = std::filesystem::temp_directory_path() / ("granflow_test_config_" + std::to_string(random()));
    } while (!std::filesystem::create_directory(dir_));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }

  std::filesystem::path dir_;
};

TEST(Config, DefaultsMatchStruct) {
  expect_same(load_config({}, {}), Config{});
  expect_same(config_from_toml("", "empty"), Config{});
  // Spot checks against the documented defaults, in case the struct changes.
  Config c = load_config({}, {});
  EXPECT_EQ(c.system.particles, 4096);
  EXPECT_EQ(c.shear.scheme, ShearScheme::sllod);
  EXPECT_EQ(c.contact.law, ContactLawKind::linear);  // today's law, so no result moves
  EXPECT_EQ(c.output.checkpoint_every, 600.0);
}

TEST(Config, PrintsEveryKeyInTableOrder) {
  EXPECT_EQ(printed_keys(to_toml(Config{}, false)), kAllKeys);
  EXPECT_EQ(printed_keys(to_toml(Config{}, true)), kAllKeys);
}

TEST(Config, DocsPrecedeEveryKeyOnlyWhenAsked) {
  std::string plain = to_toml(Config{}, false);
  EXPECT_EQ(plain.find('#'), std::string::npos);

  std::istringstream in(to_toml(Config{}, true));
  std::string line, previous;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# ", 0), 0u) << "header comment expected";
  int keys = 0;
  do {
    if (!line.empty() && line[0] != '#' && line[0] != '[') {
      ++keys;
      EXPECT_EQ(previous.rfind("# ", 0), 0u) << "no doc above: " << line;
      EXPECT_NE(previous.find("Must be"), std::string::npos) << previous;
    }
    previous = line;
  } while (std::getline(in, line));
  EXPECT_EQ(keys, static_cast<int>(kAllKeys.size()));
}

TEST(Config, FloatsPrintAsFloats) {
  std::string text = to_toml(non_default(), false);
  EXPECT_NE(text.find("size_ratio = 2.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("checkpoint_every = 0.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("seed = 4611686018427387905\n"), std::string::npos) << text;
}

TEST(Config, RoundTripsNonDefaultValues) {
  Config original = non_default();
  ASSERT_EQ(differing_keys(original, Config{}), kAllKeys) << "test data must change every key";
  for (bool docs : {false, true}) {
    SCOPED_TRACE(docs ? "with docs" : "without docs");
    expect_same(config_from_toml(to_toml(original, docs), "printed"), original);
    expect_same(config_from_toml(to_toml(Config{}, docs), "printed"), Config{});
  }
}

TEST_F(ConfigFiles, OverridesApplyAfterFileAndLaterOnesWin) {
  auto file = write("run.toml",
                    "[system]\nparticles = 100\ninitial = \"from_file.xyz\"\n"
                    "[shear]\nrate = 0.001\n");
  Config c = load_config(
      file, {"system.particles=200", "md.steps = 5", "system.particles=300", "system.initial=\"state.xyz\""});
  EXPECT_EQ(c.system.particles, 300);
  EXPECT_EQ(c.md.steps, 5);
  EXPECT_EQ(c.system.initial, "state.xyz");
  EXPECT_EQ(c.shear.rate, 0.001);                                  // from the file, not overridden
  EXPECT_EQ(c.contact.restitution, Config{}.contact.restitution);  // default
}

TEST_F(ConfigFiles, IntegerAcceptedForFloat) {
  auto file = write("int.toml", "[contact]\nstiffness = 2\n");
  EXPECT_EQ(load_config(file, {}).contact.stiffness, 2.0);
  EXPECT_EQ(load_config({}, {"shear.strain=3"}).shear.strain, 3.0);
}

TEST_F(ConfigFiles, FloatRejectedForInteger) {
  auto file = write("float.toml", "[system]\nparticles = 8.0\n");
  std::string message = error_of([&] { load_config(file, {}); });
  EXPECT_NE(message.find("system.particles"), std::string::npos) << message;
  EXPECT_NE(message.find("integer"), std::string::npos) << message;
  message = error_of([] { load_config({}, {"md.steps=10.0"}); });
  EXPECT_NE(message.find("md.steps"), std::string::npos) << message;
}

// Each bad value is tried both from a file and as a --set override.
TEST_F(ConfigFiles, RejectionsNameTheKey) {
  struct Bad {
    std::string key, value;
  };
  const std::vector<Bad> cases = {{"system.dimension", "1"},
                                  {"system.dimension", "4"},
                                  {"system.dimension", "\"3\""},
                                  {"system.particles", "7"},
                                  {"system.particles", "2"},
                                  {"system.particles", "\"many\""},
                                  {"system.volume_fraction", "0"},
                                  {"system.volume_fraction", "1"},
                                  {"system.volume_fraction", "nan"},
                                  {"system.size_ratio", "0.99"},
                                  {"system.size_ratio", "inf"},
                                  {"system.seed", "-1"},
                                  {"system.seed", "1.0"},
                                  {"system.initial", "\"\""},
                                  {"system.initial", "3"},
                                  {"system.initial", "true"},
                                  {"contact.stiffness", "0"},
                                  {"contact.stiffness", "-inf"},
                                  {"contact.stiffness", "[1.0]"},
                                  {"contact.restitution", "0"},
                                  {"contact.restitution", "1.01"},
                                  {"contact.law", "\"hooke\""},
                                  {"contact.law", "\"Hertz\""},
                                  {"contact.law", "1"},
                                  {"shear.rate", "-1e-5"},
                                  {"shear.rate", "+inf"},
                                  {"shear.strain", "-1"},
                                  {"shear.scheme", "\"SLLOD\""},
                                  {"shear.scheme", "\"lees-edwards\""},
                                  {"shear.scheme", "1"},
                                  {"md.dt", "-0.001"},
                                  {"md.dt", "nan"},
                                  {"md.skin", "0"},
                                  {"md.skin", "{ a = 1 }"},
                                  {"md.steps", "-1"},
                                  {"packing.relax_kinetic_energy", "0"},
                                  {"packing.relax_kinetic_energy", "inf"},
                                  {"packing.relax_max_steps", "0"},
                                  {"output.sample_every", "0"},
                                  {"output.snapshot_every", "-0.1"},
                                  {"output.checkpoint_every", "-1"},
                                  {"output.steady_strain", "-1"},
                                  {"output.steady_strain", "1979-05-27"}};
  for (const Bad& bad : cases) {
    std::string section = bad.key.substr(0, bad.key.find('.'));
    std::string leaf = bad.key.substr(bad.key.find('.') + 1);
    auto file = write("bad.toml", "[" + section + "]\n" + leaf + " = " + bad.value + "\n");
    for (bool from_file : {true, false}) {
      SCOPED_TRACE(bad.key + " = " + bad.value + (from_file ? " (file)" : " (--set)"));
      std::string message = error_of([&] {
        if (from_file)
          load_config(file, {});
        else
          load_config({}, {bad.key + "=" + bad.value});
      });
      EXPECT_NE(message.find(bad.key), std::string::npos) << message;
      EXPECT_NE(message.find("must be"), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

TEST(Config, ValueMessageShowsKeyValueAndAllowed) {
  std::string message = error_of([] { config_from_toml("[system]\nparticles = 7\n", "stored"); });
  EXPECT_NE(message.find("system.particles = 7: must be an even integer in [4, 2147483646]"), std::string::npos)
      << message;
  EXPECT_NE(message.find("stored"), std::string::npos) << message;
}

TEST(Config, UnknownKeySuggestsCloseKey) {
  std::string message = error_of([] { config_from_toml("[system]\npartcles = 8\n", "t"); });
  EXPECT_NE(message.find("unknown key 'system.partcles'"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'system.particles'?"), std::string::npos) << message;

  message = error_of([] { config_from_toml("[md]\nrate = 1\n", "t"); });  // wrong section
  EXPECT_NE(message.find("did you mean 'shear.rate'?"), std::string::npos) << message;

  message = error_of([] { load_config({}, {"system.partcles=8"}); });
  EXPECT_NE(message.find("did you mean 'system.particles'?"), std::string::npos) << message;

  message = error_of([] { config_from_toml("[system]\ntemperature = 1\n", "t"); });
  EXPECT_NE(message.find("system.temperature"), std::string::npos) << message;
  EXPECT_EQ(message.find("did you mean"), std::string::npos) << message;
}

TEST(Config, UnknownSectionIsRejected) {
  std::string message = error_of([] { config_from_toml("[sytem]\nparticles = 8\n", "t"); });
  EXPECT_NE(message.find("sytem"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean [system]?"), std::string::npos) << message;
  message = error_of([] { config_from_toml("[system.extra]\nx = 1\n", "t"); });
  EXPECT_NE(message.find("system.extra"), std::string::npos) << message;
}

TEST(Config, TopLevelValueIsRejected) {
  std::string message = error_of([] { config_from_toml("particles = 8\n", "t"); });
  EXPECT_NE(message.find("particles"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'system.particles'?"), std::string::npos) << message;
  message = error_of([] { config_from_toml("[[system]]\nparticles = 8\n", "t"); });
  EXPECT_NE(message.find("system"), std::string::npos) << message;
}

TEST(Config, MalformedOverrideNamesTextAndQuotes) {
  for (std::string text :
       {"system.initial=state.xyz", "system.particles", "system.particles=", "md.steps=1\nmd.dt=2"}) {
    SCOPED_TRACE(text);
    std::string message = error_of([&] { load_config({}, {text}); });
    EXPECT_NE(message.find(text.substr(0, text.find('\n'))), std::string::npos) << message;
    EXPECT_NE(message.find("quotes"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST_F(ConfigFiles, MissingFileIsNamed) {
  auto missing = dir_ / "no_such.toml";
  std::string message = error_of([&] { load_config(missing, {}); });
  EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
}

TEST_F(ConfigFiles, ParseErrorNamesFileLineAndColumn) {
  auto file = write("broken.toml", "[system]\nparticles = \n");
  std::string message = error_of([&] { load_config(file, {}); });
  EXPECT_NE(message.find(file.string() + ":2:"), std::string::npos) << message;
  EXPECT_NE(message.find("expected"), std::string::npos) << message;  // toml++'s description
}

TEST(Config, DifferingKeysInTableOrder) {
  Config a, b;
  EXPECT_TRUE(differing_keys(a, b).empty());
  b.output.steady_strain = 0.5;
  b.shear.scheme = ShearScheme::affine_remap;
  b.system.seed = 2;
  b.system.particles = 8;
  std::vector<std::string> expected = {"system.particles", "system.seed", "shear.scheme", "output.steady_strain"};
  EXPECT_EQ(differing_keys(a, b), expected);
  EXPECT_EQ(differing_keys(b, a), expected);
}

// The keys both drivers' minimisations share moved from [aqs] to
// [minimise]: user input with an old name is refused naming the new one; a
// stored config (an old run file) is read under the new names.
TEST(Config, RenamedKeysAreRefusedInInputNamingTheNewKey) {
  std::string message = error_of([] { load_config({}, {"aqs.force_tolerance=1e-9"}); });
  EXPECT_NE(message.find("aqs.force_tolerance is now minimise.force_tolerance"), std::string::npos) << message;
  message = error_of([] { load_config({}, {"aqs.max_iterations=7"}); });
  EXPECT_NE(message.find("aqs.max_iterations is now minimise.max_iterations"), std::string::npos) << message;
}

TEST(Config, StoredConfigWithOldNamesReadsUnderTheNewNames) {
  std::vector<std::string> renamed;
  const Config c =
      config_from_toml("[aqs]\nstrain = 0.2\nforce_tolerance = 1e-9\nmax_iterations = 7\n", "stored", &renamed);
  EXPECT_EQ(c.aqs.strain, 0.2);
  EXPECT_EQ(c.minimise.force_tolerance, 1e-9);
  EXPECT_EQ(c.minimise.max_iterations, 7);
  EXPECT_EQ(renamed, (std::vector<std::string>{"aqs.force_tolerance -> minimise.force_tolerance",
                                               "aqs.max_iterations -> minimise.max_iterations"}));
  EXPECT_EQ(config_from_toml("[aqs]\nforce_tolerance = 1e-9\n", "stored").minimise.force_tolerance, 1e-9);
}

TEST(Config, ChoiceNamesRoundTrip) {
  EXPECT_EQ(choice_name(ShearScheme::affine_remap), "affine-remap");
  EXPECT_EQ(choice_name(InitialStrain::continue_count), "continue");
  EXPECT_EQ(choice_name(MinimiserKind::gradient_flow), "gradient-flow");
  EXPECT_EQ(choice_name(ForceNorm::two_norm), "two");
  const Config c = load_config({}, {"aqs.minimiser=\"gradient-flow\"", "system.initial_strain=\"zero\""});
  EXPECT_EQ(c.aqs.minimiser, MinimiserKind::gradient_flow);
  EXPECT_EQ(c.system.initial_strain, InitialStrain::zero);
}

}  // namespace
}  // namespace granflow
