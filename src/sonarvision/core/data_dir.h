#pragma once
// Where the shipped data lives (models, profiles, shape datasets, cascades), in this order:
//   1. $SV_DATA_DIR, when it is set and not empty;
//   2. PREFIX/share/sonarvision, when the running executable is PREFIX/bin/NAME and that
//      folder exists: an installed copy (`cmake --install`, the Debian package), wherever its
//      prefix is;
//   3. the data/ folder of the source tree the library was built from: a build tree.

#include <filesystem>
#include <optional>

namespace sv {

/// The data folder (see above).
std::filesystem::path DataDir();

/// PREFIX/share/sonarvision for an executable PREFIX/bin/NAME when that folder exists, else
/// none. Only the path's text is looked at (no symbolic link is followed).
std::optional<std::filesystem::path> InstalledDataDir(const std::filesystem::path& executable);

/// The running executable's path (/proc/self/exe), or none where it cannot be read.
std::optional<std::filesystem::path> RunningExecutable();

/// The data/ folder of the source tree the library was built from.
std::filesystem::path SourceDataDir();

}  // namespace sv
