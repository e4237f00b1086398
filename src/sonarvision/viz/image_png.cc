#include "sonarvision/viz/image_png.h"

#include <cairo.h>

#include <cstring>

#include "sonarvision/core/error.h"
#include "sonarvision/viz/cairo_io.h"

namespace sv {

void WritePng(const ImageBgr& image, const std::filesystem::path& path) {
  if (image.empty()) throw InputError(path.string() + ": cannot write an empty image");
  viz_internal::WritePng(path, image.width, image.height, [&](cairo_t* cr) {
    cairo_surface_t* src =
        cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
    unsigned char* data = cairo_image_surface_get_data(src);
    const int stride = cairo_image_surface_get_stride(src);
    for (int y = 0; y < image.height; ++y) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + y * stride);
      for (int x = 0; x < image.width; ++x) {
        const std::uint8_t* p = image.pixel(x, y);
        row[x] = (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[1]} << 8) | p[0];
      }
    }
    cairo_surface_mark_dirty(src);
    cairo_set_source_surface(cr, src, 0, 0);
    cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
    cairo_paint(cr);
    cairo_surface_destroy(src);
  });
}

}  // namespace sv
