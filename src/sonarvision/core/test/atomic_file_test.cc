#include "sonarvision/core/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sonarvision/core/error.h"

namespace sv {
namespace {

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFile, WritesAndReplaces) {
  const auto dir = std::filesystem::temp_directory_path() / "sv_atomic_test";
  std::filesystem::create_directories(dir);
  const auto f = dir / "out.txt";
  WriteFileAtomic(f, "first");
  EXPECT_EQ(Slurp(f), "first");
  WriteFileAtomic(f, "second");
  EXPECT_EQ(Slurp(f), "second");
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename(), "out.txt") << "temp file left behind";
  }
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, FailedWriterKeepsOldFile) {
  const auto dir = std::filesystem::temp_directory_path() / "sv_atomic_test2";
  std::filesystem::create_directories(dir);
  const auto f = dir / "out.txt";
  WriteFileAtomic(f, "keep me");
  EXPECT_THROW(WriteFileAtomicWith(f,
                                   [](const std::filesystem::path& tmp) {
                                     std::ofstream(tmp) << "half";
                                     throw std::runtime_error("interrupted");
                                   }),
               std::runtime_error);
  EXPECT_EQ(Slurp(f), "keep me");
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectoryNamesThePath) {
  try {
    WriteFileAtomic("/nonexistent_dir_sv/x.txt", "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_sv/x.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace sv
