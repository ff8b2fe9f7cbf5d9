#include "io/atomic_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "io/io_error.hpp"

namespace granflow::io {

namespace {

void fsync_path(const std::filesystem::path& path, int flags, const char* what) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0)
    throw IoError(fmt::format("cannot open {} '{}' to sync it: {}", what, path.string(), std::strerror(errno)));
  const int status = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (status != 0) throw IoError(fmt::format("cannot sync {} '{}': {}", what, path.string(), std::strerror(error)));
}

std::filesystem::path folder_of(const std::filesystem::path& path) {
  const std::filesystem::path parent = path.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

}  // namespace

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  if (target.filename().empty()) throw IoError(fmt::format("'{}' names no file", target.string()));
  const std::filesystem::path temporary =
      folder_of(target) / fmt::format(".{}.{}.tmp", target.filename().string(), ::getpid());
  std::error_code ec;
  try {
    write(temporary);
    fsync_path(temporary, O_RDONLY, "file");
    std::filesystem::rename(temporary, target, ec);
    if (ec)
      throw IoError(fmt::format("cannot rename '{}' to '{}': {}", temporary.string(), target.string(), ec.message()));
  } catch (...) {
    std::filesystem::remove(temporary, ec);
    throw;
  }
  fsync_path(folder_of(target), O_RDONLY | O_DIRECTORY, "folder");
}

void refuse_clashes(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  const auto same = [](const std::filesystem::path& a, const std::filesystem::path& b) {
    std::error_code ec;
    return !a.empty() && !b.empty() &&
           std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
  };
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (const NamedPath& in : inputs)
      if (same(outputs[i].path, in.path))
        throw IoError(fmt::format("{} '{}' is {} '{}' too: writing it would destroy it; choose another file",
                                  outputs[i].what, outputs[i].path.string(), in.what, in.path.string()));
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (same(outputs[i].path, outputs[j].path))
        throw IoError(fmt::format("{} '{}' is also {}; choose another file", outputs[j].what, outputs[j].path.string(),
                                  outputs[i].what));
  }
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  write_atomically(target, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary);
    if (!out) throw IoError(fmt::format("cannot create '{}': {}", target.string(), std::strerror(errno)));
    out << text;
    out.close();
    if (!out) throw IoError(fmt::format("cannot write '{}'", target.string()));
  });
}

}  // namespace granflow::io
