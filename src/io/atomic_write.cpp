#include "io/atomic_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "io/io_error.hpp"

namespace granflow {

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

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  write_atomically(target, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary);
    if (!out) throw IoError(fmt::format("cannot create '{}': {}", target.string(), std::strerror(errno)));
    out << text;
    out.close();
    if (!out) throw IoError(fmt::format("cannot write '{}'", target.string()));
  });
}

}  // namespace granflow
