#include "run/run_guard.hpp"

#include "io/checkpoint.hpp"

namespace granflow::run {

std::string kept_checkpoint_note(const std::filesystem::path& checkpoint) {
  return std::filesystem::exists(checkpoint) ? fmt::format("the last checkpoint '{}' is kept", checkpoint.string())
                                             : std::string("no checkpoint had been written");
}

void save_checkpoint(io::Checkpoint c, const io::CheckpointArrays& arrays, io::RunFileWriter& writer,
                     const std::filesystem::path& path, const std::string& config_toml) {
  c.config_toml = config_toml;
  c.frames_written = writer.frames_written();
  c.samples_written = writer.samples_written();
  c.table_rows = writer.table_rows();
  writer.flush();  // the checkpoint's counts are then all on disk
  write_checkpoint(path, c, arrays);
}

}  // namespace granflow::run
