// The one way granflow writes an output file: into a temporary beside the
// target (same folder, so the rename cannot cross file systems; a name of
// its own per process, so it never takes over another file), fsynced,
// renamed over the target, then the folder fsynced so the rename survives
// a crash. On any failure the temporary is removed and the target is left
// as it was: a reader sees the old file or the complete new one, never part.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace granflow::io {

// `write` creates and fills the temporary it is given (and closes it).
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

void write_text_atomically(const std::filesystem::path& target, const std::string& text);

// An output or input file and what the command line calls it ("-o", "--summary-json", "input").
struct NamedPath {
  std::filesystem::path path;
  std::string what;
};

// Refuses, whatever --overwrite says, an output that is another output or
// one of the inputs (writing it would destroy the user's data). Empty
// paths are ignored; the paths need not exist.
void refuse_clashes(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

}  // namespace granflow::io
