// The granflow run file: an H5MD 1.1 file holding the per-particle
// constants, stored frames (positions, nonaffine velocities, box edges and
// observables) and the dense time series under /granflow/series.
//
// Layout (frames = stored frames, n = series samples, N particles, d dims):
//   /h5md                         version [1,1]; author/name; creator/name,version
//   /particles/all/box            dimension, boundary ["periodic" x d]
//   /particles/all/box/edges      {value [frames,d,d], step, time}; rows are the
//                                 lattice vectors, a2 = (delta, L[, 0])
//   /particles/all/position       {value [frames,N,d], step, time} (wrapped)
//   /particles/all/velocity       {value [frames,N,d], step, time} (nonaffine)
//   /particles/all/species [N] int, /particles/all/radius [N] double
//   /observables/<name>           {value [frames] or [frames,d,d], step, time}
//   /granflow/series/<name>       [n] or [n,d,d]
//   /granflow/provenance          config (string dataset); attributes mode,
//                                 format_version, hdf5_version, then every
//                                 header.provenance pair in order
//   /granflow                     attribute box_length
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "io/records.hpp"

namespace granflow {

class RunFileWriter {
 public:
  // Creates a new run file and writes the header. An existing path is
  // refused (left untouched) unless overwrite is true.
  static RunFileWriter create(const std::filesystem::path& path, const RunHeader& header,
                              bool overwrite);

  // Reopens a run file to continue after a checkpoint: keeps the first
  // frames_keep frames and samples_keep samples, then appends after them.
  static RunFileWriter reopen(const std::filesystem::path& path, std::int64_t frames_keep,
                              std::int64_t samples_keep);

  RunFileWriter(RunFileWriter&&) noexcept = default;
  RunFileWriter& operator=(RunFileWriter&& other) noexcept;
  RunFileWriter(const RunFileWriter&) = delete;
  RunFileWriter& operator=(const RunFileWriter&) = delete;
  ~RunFileWriter();  // flushes and closes; reports a failure on stderr, never throws

  void write_frame(const Frame& frame);
  void append_sample(const Sample& sample);  // buffered, written in blocks
  void flush();                              // buffered samples + H5Fflush

  std::int64_t frames_written() const { return frames_; }
  std::int64_t samples_written() const {
    return samples_on_disk_ + static_cast<std::int64_t>(pending_.size());
  }

 private:
  RunFileWriter(h5::File file, std::string name, int dimension, std::int64_t particles,
                double box_length, std::int64_t frames, std::int64_t samples);
  void write_pending_samples();
  void close_quietly() noexcept;

  h5::File file_;
  std::string name_;  // for messages
  int dimension_ = 3;
  std::int64_t particles_ = 0;
  double box_length_ = 0;
  std::int64_t frames_ = 0;
  std::int64_t samples_on_disk_ = 0;
  std::vector<Sample> pending_;
};

class RunFileReader {
 public:
  explicit RunFileReader(const std::filesystem::path& path);

  RunHeader header() const;
  std::int64_t frame_count() const;
  // index < 0 counts from the end (-1 = last).
  Frame frame(std::int64_t index) const;
  std::vector<Sample> samples() const;  // the pressure_tensor_{kinetic,elastic,damping} are not in the series

 private:
  h5::File file_;
  std::string name_;
  int dimension_ = 3;
  std::int64_t particles_ = 0;
  double box_length_ = 0;
};

// True when the file is a granflow checkpoint rather than a run file.
// False for a missing or non-HDF5 file (opening it then gives the error).
bool is_checkpoint_file(const std::filesystem::path& path);

}  // namespace granflow
