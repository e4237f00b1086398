#include "sonarvision/viz/image_png.h"

#include <cairo.h>

#include <cstring>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"

namespace sv {

void WritePng(const ImageBgr& image, const std::filesystem::path& path) {
  if (image.empty()) throw InputError(path.string() + ": cannot write an empty image");
  WriteFileAtomicWith(path, [&](const std::filesystem::path& tmp) {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
    unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    for (int y = 0; y < image.height; ++y) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + y * stride);
      for (int x = 0; x < image.width; ++x) {
        const std::uint8_t* p = image.pixel(x, y);
        row[x] = (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[1]} << 8) | p[0];
      }
    }
    cairo_surface_mark_dirty(s);
    const cairo_status_t st = cairo_surface_write_to_png(s, tmp.c_str());
    cairo_surface_destroy(s);
    if (st != CAIRO_STATUS_SUCCESS) {
      throw InputError(path.string() + ": cannot write PNG: " + cairo_status_to_string(st));
    }
  });
}

}  // namespace sv
