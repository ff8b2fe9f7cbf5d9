// The analyses `granflow analyze` can run, named once: the command line
// parses names into Parts, everything else compares enums.
#pragma once
#include <array>
#include <optional>
#include <set>
#include <string>
#include <string_view>

namespace granflow::analysis {

enum class Part { spectrum, correlation, pdf, vorticity, clusters };

inline constexpr std::array<Part, 5> kAllParts{Part::spectrum, Part::correlation, Part::pdf, Part::vorticity,
                                               Part::clusters};

inline std::string_view part_name(Part p) {
  switch (p) {
    case Part::spectrum:
      return "spectrum";
    case Part::correlation:
      return "correlation";
    case Part::pdf:
      return "pdf";
    case Part::vorticity:
      return "vorticity";
    case Part::clusters:
      return "clusters";
  }
  return "";
}

inline std::optional<Part> part_named(std::string_view name) {
  for (Part p : kAllParts)
    if (part_name(p) == name) return p;
  return std::nullopt;
}

using Parts = std::set<Part>;

inline Parts all_parts() { return Parts(kAllParts.begin(), kAllParts.end()); }

}  // namespace granflow::analysis
