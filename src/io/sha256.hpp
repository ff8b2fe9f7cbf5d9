// SHA-256 of a file (FIPS 180-4), for recording what a run file was made from.
#pragma once
#include <filesystem>
#include <string>

namespace granflow::io {

// Lower-case hex digest of the file's bytes; IoError naming the file when it cannot be read.
std::string sha256_of_file(const std::filesystem::path& file);

// Of a byte string (the tests check the FIPS examples).
std::string sha256_of(const std::string& bytes);

}  // namespace granflow::io
