#pragma once
// Camera images (ImageBgr) written as PNG files, e.g. the frames `sim run --record DIR` saves.
#include <filesystem>

#include "sonarvision/core/image.h"

namespace sv {
/// Writes a BGR image as PNG, atomically. Throws InputError naming the path on failure.
void WritePng(const ImageBgr& image, const std::filesystem::path& path);
}  // namespace sv
