// The measured E(k) exponent from analyze outputs: reading the attribute,
// its route, and combining several files.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>

#include "avalanche/measured_spectrum.hpp"
#include "io/format_version.hpp"
#include "io/h5.hpp"

namespace granflow::avalanche {
namespace {

namespace fs = std::filesystem;

TEST(MeasuredSpectrum, CombinesByRoute) {
  const double nan = std::nan("");
  const std::vector<MeasuredSpectrum> files{
      {"a", "md", 0.4, 0.1}, {"b", "md", 0.6, 0.1}, {"c", "aqs", 0.2, 0.05}, {"d", "", 0.3, 0.1}};
  // md: a, b and the route-less d; equal errors -> plain mean, error 0.1/sqrt(3).
  const CombinedExponent md = combine_measured(files, "md");
  EXPECT_EQ(md.files, 3u);
  EXPECT_NEAR(md.value, (0.4 + 0.6 + 0.3) / 3, 1e-12);
  EXPECT_NEAR(md.stderr_, 0.1 / std::sqrt(3.0), 1e-12);
  // aqs: c (weight 400) and d (weight 100).
  const CombinedExponent aqs = combine_measured(files, "aqs");
  EXPECT_NEAR(aqs.value, (400 * 0.2 + 100 * 0.3) / 500, 1e-12);
  // Without errors: the mean, with the standard error of the spread.
  const CombinedExponent plain = combine_measured({{"a", "md", 0.4, nan}, {"b", "md", 0.6, 0.1}}, "md");
  EXPECT_NEAR(plain.value, 0.5, 1e-12);
  EXPECT_NEAR(plain.stderr_, 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(combine_measured({{"a", "md", 0.4, nan}}, "md").stderr_));
  // Another route sees only the route-less file.
  EXPECT_EQ(combine_measured(files, "other").files, 1u);
  EXPECT_TRUE(std::isnan(combine_measured({}, "md").value));
}

TEST(MeasuredSpectrum, ReadsTheAnalyzeAttribute) {
  std::string pattern = (fs::temp_directory_path() / "granflow_spectrum_XXXXXX").string();
  ASSERT_NE(mkdtemp(pattern.data()), nullptr);
  const fs::path dir = pattern;
  {
    io::h5::File f = io::h5::create_file(dir / "ana.h5", false);
    const io::h5::Group g = io::h5::create_group(f, "/analysis/spectrum");
    io::h5::write_attribute(g, "exponent", 0.47);
    io::h5::write_attribute(g, "exponent_stderr", 0.02);
    // As analyze writes it: its own mode is no route, its inputs' is.
    const io::h5::Group prov = io::h5::create_group(f, "/granflow/provenance");
    io::h5::write_attribute(prov, "mode", std::string("analyze"));
    io::h5::write_attribute(prov, "input_modes", std::vector<std::string>{"aqs", "aqs"});
    io::h5::File mixed = io::h5::create_file(dir / "mixed.h5", false);
    io::h5::write_attribute(io::h5::create_group(mixed, "/analysis/spectrum"), "exponent", 0.4);
    io::h5::write_attribute(io::h5::create_group(mixed, "/granflow/provenance"), "input_modes",
                            std::vector<std::string>{"md", "aqs"});
    io::h5::File e = io::h5::create_file(dir / "noexp.h5", false);
    io::h5::create_group(e, "/analysis/spectrum");
    io::h5::File old = io::h5::create_file(dir / "old.h5", false);
    io::h5::write_attribute(io::h5::create_group(old, "/analysis/spectrum"), "exponent", 0.4);
    for (hid_t file : {f.get(), mixed.get(), e.get()}) io::write_format_version(file);  // as analyze writes it
  }
  // A file without this build's format version is refused by name.
  try {
    read_measured_spectrum(dir / "old.h5");
    FAIL() << "no exception";
  } catch (const io::IoError& err) {
    EXPECT_NE(std::string(err.what()).find("format_version"), std::string::npos) << err.what();
  }
  const MeasuredSpectrum m = read_measured_spectrum(dir / "ana.h5");
  EXPECT_EQ(m.exponent, 0.47);
  EXPECT_EQ(m.stderr_, 0.02);
  EXPECT_EQ(m.route, "aqs");
  EXPECT_EQ(read_measured_spectrum(dir / "mixed.h5").route, "mixed");
  try {
    read_measured_spectrum(dir / "noexp.h5");
    FAIL() << "no exception";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("noexp.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("exponent"), std::string::npos);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace granflow::avalanche
