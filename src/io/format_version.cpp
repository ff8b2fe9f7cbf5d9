#include "io/format_version.hpp"

#include <fmt/format.h>

#include "io/io_error.hpp"

namespace granflow::io {

void write_format_version(hid_t file) {
  const h5::Group g =
      h5::exists(file, "/granflow") ? h5::open_group(file, "/granflow") : h5::create_group(file, "/granflow");
  h5::write_attribute(g, "format_version", fmt::format("{}.{}", kFormatMajor, kFormatMinor));
}

void check_format_version(hid_t file, const std::string& name, const std::string& what) {
  if (!h5::exists(file, "/granflow") || !h5::has_attribute(h5::open_group(file, "/granflow"), "format_version"))
    throw IoError(
        fmt::format("'{}' has no /granflow format_version: not a {} of this granflow (format {}.x); "
                    "it may come from an older granflow (format 1): rerun it",
                    name, what, kFormatMajor));
  const auto version = h5::read_attribute<std::string>(h5::open_group(file, "/granflow"), "format_version");
  int major = -1;
  try {
    major = std::stoi(version);
  } catch (const std::exception&) {
  }
  if (major != kFormatMajor)
    throw IoError(
        fmt::format("'{}': {} format version {} is {} than this granflow's {}.x; use a granflow of "
                    "format {} to read it",
                    name, what, version, major > kFormatMajor ? "newer" : "older", kFormatMajor,
                    major < 0 ? version : std::to_string(major)));
}

}  // namespace granflow::io
