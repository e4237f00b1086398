#pragma once
// Internal to viz: draw once, write as PNG or SVG atomically.

#include <cairo.h>

#include <filesystem>
#include <functional>

namespace sv::viz_internal {

using DrawFn = std::function<void(cairo_t*)>;
void WritePng(const std::filesystem::path& path, int width, int height, const DrawFn& draw);
void WriteSvg(const std::filesystem::path& path, double width, double height, const DrawFn& draw);

}  // namespace sv::viz_internal
