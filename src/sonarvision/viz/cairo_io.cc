#include "sonarvision/viz/cairo_io.h"

#include <cairo-svg.h>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"

namespace sv::viz_internal {

void WritePng(const std::filesystem::path& path, int width, int height, const DrawFn& draw) {
  WriteFileAtomicWith(path, [&](const std::filesystem::path& tmp) {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
    cairo_t* cr = cairo_create(s);
    draw(cr);
    cairo_destroy(cr);
    const cairo_status_t st = cairo_surface_write_to_png(s, tmp.c_str());
    cairo_surface_destroy(s);
    if (st != CAIRO_STATUS_SUCCESS) {
      throw InputError(path.string() + ": cannot write PNG: " + cairo_status_to_string(st));
    }
  });
}

void WriteSvg(const std::filesystem::path& path, double width, double height, const DrawFn& draw) {
  WriteFileAtomicWith(path, [&](const std::filesystem::path& tmp) {
    cairo_surface_t* s = cairo_svg_surface_create(tmp.c_str(), width, height);
    cairo_t* cr = cairo_create(s);
    draw(cr);
    cairo_destroy(cr);
    cairo_surface_finish(s);
    const cairo_status_t st = cairo_surface_status(s);
    cairo_surface_destroy(s);
    if (st != CAIRO_STATUS_SUCCESS) {
      throw InputError(path.string() + ": cannot write SVG: " + cairo_status_to_string(st));
    }
  });
}

}  // namespace sv::viz_internal
