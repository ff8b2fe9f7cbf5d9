// One event catalogue for both routes (AQS steps and MD energy drops), in
// the code units of the run files (k_s = 1, lengths in 2 R_S), and its HDF5
// form: one 1-D dataset per column, all of equal length, each with a `unit`
// attribute. The column names are those of an AQS run file's /granflow/events.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <hdf5.h>

namespace granflow::avalanche {

struct EventCatalogue {
  // Per event. Columns a route cannot measure hold NaN (doubles) or -1 (ints).
  std::vector<std::int64_t> step;             // AQS step / MD step at the start of the drop
  std::vector<double> strain;                 // strain at the start of the drop
  std::vector<double> energy_drop;            // U_before - U_after > 0 [k_s (2R_S)^2]
  std::vector<double> stress_drop;            // sigma_before - sigma_after [k_s/(2R_S)^(d-2)]
  std::vector<double> duration;               // MD: time over the drop [code time]; AQS: NaN
  std::vector<double> strain_span;            // MD: strain over the drop; AQS: NaN
  std::vector<std::int64_t> moved_particles;  // AQS only, else -1
  std::vector<double> participation_ratio;    // AQS only, else NaN
  std::vector<double> radius_of_gyration;     // AQS only, else NaN [2R_S]

  std::size_t size() const { return energy_drop.size(); }
  // Throws std::invalid_argument when the columns differ in length.
  void check_consistent() const;
  // Appends event i of `other`.
  void push_from(const EventCatalogue& other, std::size_t i);
};

// Writes the catalogue as datasets of a new group `path` under `loc`.
void write_catalogue(hid_t loc, const std::string& path, const EventCatalogue& events);

// Reads a group written by write_catalogue (or an AQS /granflow/events
// group, whose MD-only columns may be absent). Throws IoError naming the
// file and the dataset when a required column is missing or lengths differ.
EventCatalogue read_catalogue(hid_t loc, const std::string& path);

}  // namespace granflow::avalanche
