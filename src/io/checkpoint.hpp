// Checkpoint files: everything needed to continue a run bit for bit, in a
// separate small HDF5 file. Layout: group /granflow/checkpoint with
//   /granflow attribute format_version (io/format_version.hpp)
//   attributes dimension, box_length, step, time, strain, continuous_offset
//              (the offset as the engine holds it, not folded), build_offset,
//              build_strain, frames_written, samples_written, and rows_<table>
//              for each of the driver's own tables
//   datasets   config (string), tag [N] int64, species [N] int, radius [N],
//              position, velocity, force, build_position [N,d] double
// Doubles are stored as IEEE little-endian binary64, so they round-trip
// bitwise (NaN payloads and signed zeros included).
#pragma once
#include <filesystem>

#include "io/h5.hpp"
#include "io/records.hpp"

namespace granflow::io {

// The group whose presence marks a file as a checkpoint.
inline constexpr const char* kCheckpointGroup = "/granflow/checkpoint";

// Atomic replace (io/atomic_write.hpp), so path always holds a complete checkpoint.
// The particle arrays are `arrays`; checkpoint's own are not read.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint, const CheckpointArrays& arrays);
inline void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  write_checkpoint(path, checkpoint, arrays_of(checkpoint));
}

// Reads and checks a checkpoint: sizes, tags and values must be consistent.
Checkpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace granflow::io
