// The one atomic write: the target holds the old file or the complete new
// one; a failing writer leaves the target as it was and no temporary; a
// file that happens to be called TARGET.tmp is never touched.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_write.hpp"
#include "io/io_error.hpp"

namespace fs = std::filesystem;

namespace granflow {
namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class AtomicWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("granflow_atomic_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t entries() const {
    return std::size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(AtomicWrite, ReplacesTheTargetWhole) {
  const fs::path target = dir_ / "out.json";
  io::write_text_atomically(target, "old\n");
  io::write_text_atomically(target, "new\n");
  EXPECT_EQ(read(target), "new\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicWrite, FailureLeavesTheTargetAndNoTemporary) {
  const fs::path target = dir_ / "out.h5";
  io::write_text_atomically(target, "kept\n");
  EXPECT_THROW(io::write_atomically(target,
                                    [](const fs::path& tmp) {
                                      std::ofstream(tmp) << "half";
                                      throw std::runtime_error("disk full");
                                    }),
               std::runtime_error);
  EXPECT_EQ(read(target), "kept\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicWrite, NeverTouchesAFileNamedLikeATemporary) {
  const fs::path target = dir_ / "frame.xyz";
  const fs::path bystander = dir_ / "frame.xyz.tmp";
  std::ofstream(bystander) << "a user's file\n";
  io::write_text_atomically(target, "frame\n");
  EXPECT_EQ(read(bystander), "a user's file\n");
  EXPECT_EQ(read(target), "frame\n");
}

TEST_F(AtomicWrite, MissingFolderIsAnIoErrorNamingTheFile) {
  const fs::path target = dir_ / "no" / "such" / "out.json";
  try {
    io::write_text_atomically(target, "x");
    FAIL() << "no exception";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("out.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granflow
