#include "sonarvision/core/data_dir.h"

#include <cstdlib>
#include <system_error>

#ifndef SONARVISION_SOURCE_DIR
#define SONARVISION_SOURCE_DIR "."
#endif

namespace sv {

std::filesystem::path DataDir() {
  if (const char* d = std::getenv("SV_DATA_DIR"); d != nullptr && *d != '\0') return d;
  if (const auto exe = RunningExecutable()) {
    if (auto installed = InstalledDataDir(*exe)) return *installed;
  }
  return SourceDataDir();
}

std::optional<std::filesystem::path> InstalledDataDir(const std::filesystem::path& executable) {
  const std::filesystem::path bin = executable.parent_path();
  if (bin.filename() != "bin") return std::nullopt;
  std::filesystem::path data = bin.parent_path() / "share" / "sonarvision";
  std::error_code ec;
  if (!std::filesystem::is_directory(data, ec)) return std::nullopt;
  return data;
}

std::optional<std::filesystem::path> RunningExecutable() {
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return std::nullopt;
  return exe;
}

std::filesystem::path SourceDataDir() {
  return std::filesystem::path(SONARVISION_SOURCE_DIR) / "data";
}

}  // namespace sv
