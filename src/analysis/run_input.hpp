// Reading analysis snapshots from granflow run files (MD or AQS).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/snapshot.hpp"
#include "io/h5.hpp"

namespace granflow::analysis {

// One input run file: its shape and the frames inside a strain window.
struct RunInput {
  std::filesystem::path path;
  std::string mode;  // "md" or "aqs" (provenance attribute)
  int dimension = 3;
  std::int64_t particles = 0;
  double box_length = 0;
  double mean_diameter = 0;          // d_m = R_S + R_L, from the file's radii
  std::string field_path;            // the dataset the nonaffine field is read from
  std::vector<std::int64_t> frames;  // frame indices with strain in the window
  std::vector<double> strains;       // their strains
};

// Opens and validates `path` (a granflow run file with frames), picks the
// field and selects the frames with from <= strain <= to. Throws IoError
// naming the file when it is not a run file, has no field or no frame in
// the window.
RunInput open_run_input(const std::filesystem::path& path, double from_strain, double to_strain);

// The per-particle field of a run file: /particles/all/velocity when
// present (MD), else /particles/all/displacement (AQS). IoError naming the
// file when it has neither.
std::string pick_field_path(hid_t file, const std::string& name);

template <int D>
Snapshot<D> read_snapshot(const RunInput& input, std::size_t which);

}  // namespace granflow::analysis
