#include "sonarvision/core/data_dir.h"

#include <cstdlib>

#ifndef SONARVISION_SOURCE_DIR
#define SONARVISION_SOURCE_DIR "."
#endif

namespace sv {

std::filesystem::path DataDir() {
  if (const char* d = std::getenv("SV_DATA_DIR"); d != nullptr && *d != '\0') return d;
  return std::filesystem::path(SONARVISION_SOURCE_DIR) / "data";
}

}  // namespace sv
