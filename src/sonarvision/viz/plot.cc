#include "sonarvision/viz/plot.h"

#include <cairo.h>

#include <algorithm>
#include <cstdio>

#include "sonarvision/core/error.h"
#include "sonarvision/core/geometry.h"
#include "sonarvision/viz/cairo_io.h"

namespace sv {
namespace {
/// White page, the title at the top left, then the 11-pt font for labels.
void BeginChart(cairo_t* cr, double left, const std::string& title) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 14);
  cairo_move_to(cr, left, 24);
  cairo_show_text(cr, title.c_str());
  cairo_set_font_size(cr, 11);
}
}  // namespace

void WriteBarChartPng(const BarChart& c, const std::filesystem::path& path) {
  if (c.labels.size() != c.values.size())
    throw InputError("bar chart: labels and values differ in count");
  const int n = static_cast<int>(c.values.size());
  const double bar = 44, gap = 10, left = 60, right = 20, top = 40, bottom = 60, plot_h = 260;
  const int W = static_cast<int>(left + right + std::max(1, n) * (bar + gap));
  const int H = static_cast<int>(top + plot_h + bottom);
  viz_internal::WritePng(path, W, H, [&](cairo_t* cr) {
    BeginChart(cr, left, c.title);
    // Axes and grid.
    for (int k = 0; k <= 4; ++k) {
      const double y = top + plot_h * (1.0 - k / 4.0);
      cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
      cairo_move_to(cr, left, y);
      cairo_line_to(cr, W - right, y);
      cairo_set_line_width(cr, 1);
      cairo_stroke(cr);
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.2f", k / 4.0);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_move_to(cr, 20, y + 4);
      cairo_show_text(cr, buf);
    }
    for (int i = 0; i < n; ++i) {
      const double x = left + gap / 2 + i * (bar + gap);
      const double v = c.values[static_cast<std::size_t>(i)];
      if (v >= 0) {
        const double h = plot_h * std::min(1.0, v);
        cairo_rectangle(cr, x, top + plot_h - h, bar, h);
        cairo_set_source_rgb(cr, 0.16, 0.42, 0.78);
        cairo_fill(cr);
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_move_to(cr, x + 2, top + plot_h + 16);
      cairo_show_text(cr, c.labels[static_cast<std::size_t>(i)].c_str());
    }
    cairo_move_to(cr, left, H - 14);
    cairo_show_text(cr, c.x_label.c_str());
  });
}

}  // namespace sv

namespace sv {
namespace {
void DrawRoc(
    cairo_t* cr, double W, double H, const std::string& title,
    const std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>>& curves) {
  const double left = 60, top = 40, size = std::min(W - 80, H - 100);
  BeginChart(cr, left, title);
  auto X = [&](double x) { return left + x * size; };
  auto Y = [&](double y) { return top + (1 - y) * size; };
  cairo_set_line_width(cr, 1);
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  for (int k = 0; k <= 4; ++k) {
    cairo_move_to(cr, X(k / 4.0), Y(0));
    cairo_line_to(cr, X(k / 4.0), Y(1));
    cairo_move_to(cr, X(0), Y(k / 4.0));
    cairo_line_to(cr, X(1), Y(k / 4.0));
  }
  cairo_stroke(cr);
  const double dash[] = {4, 4};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, X(0), Y(0));
  cairo_line_to(cr, X(1), Y(1));
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, X(0), Y(1), size, size);
  cairo_stroke(cr);
  for (int k = 0; k <= 4; ++k) {
    char b[8];
    std::snprintf(b, sizeof b, "%.2f", k / 4.0);
    cairo_move_to(cr, X(k / 4.0) - 10, Y(0) + 16);
    cairo_show_text(cr, b);
    cairo_move_to(cr, 22, Y(k / 4.0) + 4);
    cairo_show_text(cr, b);
  }
  cairo_move_to(cr, X(0.3), Y(0) + 34);
  cairo_show_text(cr, "false positive rate");
  cairo_save(cr);
  cairo_move_to(cr, 14, Y(0.3));
  cairo_rotate(cr, -kPi / 2);
  cairo_show_text(cr, "true positive rate");
  cairo_restore(cr);
  static const double colors[][3] = {
      {0.16, 0.42, 0.78}, {0.85, 0.33, 0.10}, {0.2, 0.6, 0.2}, {0.5, 0.2, 0.6}};
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto& pts = curves[i].second;
    const auto* col = colors[i % 4];
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_set_line_width(cr, 2);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (k == 0) {
        cairo_move_to(cr, X(pts[k].first), Y(pts[k].second));
      } else {
        cairo_line_to(cr, X(pts[k].first), Y(pts[k].second));
      }
    }
    cairo_stroke(cr);
    cairo_move_to(cr, X(0.55), Y(0.25 - 0.07 * i));
    cairo_show_text(cr, ("class " + curves[i].first).c_str());
  }
}
}  // namespace

void WriteRocPicture(
    const std::string& title,
    const std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>>& curves,
    const std::filesystem::path& png, const std::filesystem::path& svg) {
  const int W = 480, H = 520;
  auto draw = [&](cairo_t* cr) { DrawRoc(cr, W, H, title, curves); };
  if (!png.empty()) viz_internal::WritePng(png, W, H, draw);
  if (!svg.empty()) viz_internal::WriteSvg(svg, W, H, draw);
}

}  // namespace sv
