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
//   /particles/all/velocity       {value [frames,N,d], step, time} (md: nonaffine velocity)
//   /particles/all/displacement   {value [frames,N,d], step} (aqs: nonaffine displacement
//                                 since the previous frame; aqs elements have no time)
//   /particles/all/species [N] int, /particles/all/radius [N] double
//   /observables/<name>           {value [frames] or [frames,d,d], step, time}
//   /granflow/series/<name>       [n] or [n,d,d] (time only where the driver has one)
//   /granflow/<table>/<column>    a driver's own tables (aqs steps, events): [rows] or
//                                 [rows, ...]; attribute columns lists them
//   /granflow/provenance          config (string dataset); attributes mode,
//                                 hdf5_version, then every header.provenance pair in order
//   /granflow/provenance/resumes  attributes <k>_time, <k>_command_line, <k>_threads
//   /granflow                     attributes box_length, format_version (io/format_version.hpp)
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "io/records.hpp"

namespace granflow::io {

// One row of a driver table: int64 counts and double columns of any shape.
struct TableRow {
  struct Count {
    std::string name;
    std::int64_t value;
  };
  struct Values {
    std::string name;
    std::vector<double> data;
    std::vector<hsize_t> shape;  // per row; empty = one number
    std::string unit;
  };
  std::vector<Count> counts;
  std::vector<Values> values;
};

// The run file is open only while a write is in progress (frames, and
// blocks of samples and table rows), so a writer killed at any other moment
// leaves a complete, closed file, and no HDF5 metadata cache is held
// between writes.
class RunFileWriter {
 public:
  // Creates a new run file and writes the header. An existing path is
  // refused (left untouched) unless overwrite is true.
  static RunFileWriter create(const std::filesystem::path& path, const RunHeader& header, bool overwrite);

  // Reopens a run file to continue after checkpoint `at`: keeps the frames,
  // samples and table rows it counted, drops what came after, and records
  // the resume in the provenance.
  static RunFileWriter reopen(const std::filesystem::path& path, const Checkpoint& at, const ResumeRecord& resume);

  RunFileWriter(RunFileWriter&&) noexcept = default;
  RunFileWriter& operator=(RunFileWriter&& other) noexcept;
  RunFileWriter(const RunFileWriter&) = delete;
  RunFileWriter& operator=(const RunFileWriter&) = delete;
  ~RunFileWriter();  // flushes and closes; reports a failure on stderr, never throws

  void write_frame(const Frame& frame);
  void append_sample(const Sample& sample);  // buffered, written in blocks
  // Appends a row to /granflow/<table>, created with the first row's columns.
  void append_table_row(const std::string& table, const TableRow& row);
  void flush();  // writes the buffered samples and table rows

  std::int64_t frames_written() const { return frames_; }
  std::int64_t samples_written() const { return samples_on_disk_ + static_cast<std::int64_t>(pending_.size()); }
  std::vector<std::pair<std::string, std::int64_t>> table_rows() const;
  std::int64_t table_rows(const std::string& table) const;

 private:
  RunFileWriter(std::string name, int dimension, std::int64_t particles, double box_length, RunContents contents,
                std::int64_t frames, std::int64_t samples);
  // Opens the file, runs write, flushes and closes it (also on a throw).
  template <class Write>
  void writing(Write&& write);
  void write_pending();
  void write_table_row(const std::string& table, const TableRow& row, hsize_t index);
  void close_quietly() noexcept;

  h5::File file_;     // open only inside writing()
  std::string name_;  // for messages
  int dimension_ = 3;
  std::int64_t particles_ = 0;
  double box_length_ = 0;
  RunContents contents_;
  std::int64_t frames_ = 0;
  std::int64_t samples_on_disk_ = 0;
  std::vector<Sample> pending_;
  std::vector<std::pair<std::string, TableRow>> pending_rows_;
  std::map<std::string, std::int64_t> table_rows_;
};

class RunFileReader {
 public:
  explicit RunFileReader(const std::filesystem::path& path);

  RunHeader header() const;
  // What the frames hold; require() refuses, by name, what a reader needs and the file lacks.
  const RunContents& contents() const { return contents_; }
  void require(const RunContents& needed, const std::string& by) const;
  std::vector<ResumeRecord> resumes() const;
  std::int64_t frame_count() const;
  // index < 0 counts from the end (-1 = last). A field the file lacks stays empty.
  Frame frame(std::int64_t index) const;
  // The pressure_tensor_{kinetic,elastic,damping} are not in the series; time is NaN where absent.
  std::vector<Sample> samples() const;
  // A driver table's columns (IoError naming the path when absent).
  bool has_table(const std::string& table) const;
  std::vector<double> table_column(const std::string& table, const std::string& column) const;
  std::vector<std::int64_t> table_counts(const std::string& table, const std::string& column) const;
  std::vector<double> table_rows_of(const std::string& table, const std::string& column, std::int64_t first,
                                    std::int64_t count) const;

 private:
  std::string header_mode() const;

  h5::File file_;
  std::string name_;
  int dimension_ = 3;
  std::int64_t particles_ = 0;
  double box_length_ = 0;
  RunContents contents_;
};

// True when the file is a granflow checkpoint rather than a run file.
// False for a missing or non-HDF5 file (opening it then gives the error).
bool is_checkpoint_file(const std::filesystem::path& path);

}  // namespace granflow::io
