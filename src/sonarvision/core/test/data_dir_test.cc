#include "sonarvision/core/data_dir.h"

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "sonarvision/core/version.h"

namespace sv {
namespace {

namespace fs = std::filesystem;

// A fresh folder under the system's temporary one, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "sv-data-dir-XXXXXX").string();
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Sets (or, with nullopt, unsets) SV_DATA_DIR for one test and puts back what it was.
class DataDirEnv {
 public:
  explicit DataDirEnv(const std::optional<std::string>& value) {
    if (const char* old = std::getenv("SV_DATA_DIR")) old_ = old;
    if (value) {
      setenv("SV_DATA_DIR", value->c_str(), 1);
    } else {
      unsetenv("SV_DATA_DIR");
    }
  }
  ~DataDirEnv() {
    if (old_) {
      setenv("SV_DATA_DIR", old_->c_str(), 1);
    } else {
      unsetenv("SV_DATA_DIR");
    }
  }
  DataDirEnv(const DataDirEnv&) = delete;
  DataDirEnv& operator=(const DataDirEnv&) = delete;

 private:
  std::optional<std::string> old_;
};

void Touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "";
}

TEST(DataDir, TheEnvironmentComesFirst) {
  DataDirEnv env("/somewhere/data");
  EXPECT_EQ(DataDir(), fs::path("/somewhere/data"));
}

TEST(DataDir, AnEmptyEnvironmentValueIsUnset) {
  DataDirEnv env("");
  EXPECT_EQ(DataDir(), SourceDataDir());
}

TEST(DataDir, OutsideAnInstalledPrefixItIsTheSourceTreesData) {
  // The test binary lives in the build tree, not in a PREFIX/bin beside a share/sonarvision.
  DataDirEnv env(std::nullopt);
  EXPECT_EQ(DataDir(), SourceDataDir());
  EXPECT_TRUE(fs::is_regular_file(SourceDataDir() / "profiles" / "default.yaml"))
      << SourceDataDir();
}

TEST(DataDir, TheRunningExecutableIsThisTest) {
  const auto exe = RunningExecutable();
  ASSERT_TRUE(exe.has_value());
  EXPECT_TRUE(exe->is_absolute());
  EXPECT_EQ(exe->filename(), "core_data_dir_test");
  EXPECT_TRUE(fs::is_regular_file(*exe));
}

TEST(InstalledDataDir, PrefixBinFindsPrefixShareSonarvision) {
  TempDir prefix;
  ASSERT_FALSE(prefix.path().empty());
  Touch(prefix.path() / "bin" / "sonarvision");
  fs::create_directories(prefix.path() / "share" / "sonarvision");
  const auto d = InstalledDataDir(prefix.path() / "bin" / "sonarvision");
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(*d, prefix.path() / "share" / "sonarvision");
}

TEST(InstalledDataDir, NoneWithoutTheShareFolder) {
  TempDir prefix;
  ASSERT_FALSE(prefix.path().empty());
  Touch(prefix.path() / "bin" / "sonarvision");
  EXPECT_FALSE(InstalledDataDir(prefix.path() / "bin" / "sonarvision").has_value());
  // A file in its place is not a data folder either.
  Touch(prefix.path() / "share" / "sonarvision");
  EXPECT_FALSE(InstalledDataDir(prefix.path() / "bin" / "sonarvision").has_value());
}

TEST(InstalledDataDir, NoneOutsideABinFolder) {
  TempDir prefix;
  ASSERT_FALSE(prefix.path().empty());
  fs::create_directories(prefix.path() / "share" / "sonarvision");
  Touch(prefix.path() / "tools" / "sonarvision");
  EXPECT_FALSE(InstalledDataDir(prefix.path() / "tools" / "sonarvision").has_value());
  EXPECT_FALSE(InstalledDataDir(prefix.path() / "sonarvision").has_value());
}

TEST(Version, IsTheConfiguredOne) {
  const std::string v = kVersion;
  EXPECT_EQ(v, SONARVISION_VERSION);
  EXPECT_EQ(v, std::to_string(SONARVISION_VERSION_MAJOR) + "." +
                   std::to_string(SONARVISION_VERSION_MINOR) + "." +
                   std::to_string(SONARVISION_VERSION_PATCH));
}

}  // namespace
}  // namespace sv
