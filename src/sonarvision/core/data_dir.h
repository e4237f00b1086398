#pragma once
// Where the shipped data lives (models, profiles, worlds): $SV_DATA_DIR when it is set, else
// the data/ folder of the source tree the library was built from.

#include <filesystem>

namespace sv {

/// The data folder: $SV_DATA_DIR, or the build's source tree's data/.
std::filesystem::path DataDir();

}  // namespace sv
