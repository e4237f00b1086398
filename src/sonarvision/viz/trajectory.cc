#include "sonarvision/viz/trajectory.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "sonarvision/core/error.h"
#include "sonarvision/sonar/ring.h"
#include "sonarvision/viz/cairo_io.h"

namespace sv {

void TrajectoryPictureOptions::Validate() const {
  if (!(max_side_px >= 100 && max_side_px <= 20000)) {
    throw InputError("picture: max_side_px must be in [100, 20000]");
  }
  if (!(cones_every_s >= 0)) throw InputError("picture: cones_every_s must be >= 0");
}

namespace {

struct Frame {
  Vec2 lo;     // world point at the picture's lower-left
  double ppm;  // pixels per metre
  double width_px, height_px;
  double margin_px = 30;
  double X(double x) const { return margin_px + (x - lo.x) * ppm; }
  double Y(double y) const { return height_px - margin_px - (y - lo.y) * ppm; }
};

Frame MakeFrame(const World& w, const RunResult& run, double max_side_px) {
  Vec2 lo{0, 0}, hi = w.size_m;
  auto grow = [&](Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  for (const Wall& wall : w.walls) {
    grow(wall.segment.a);
    grow(wall.segment.b);
  }
  if (w.grid) {
    grow(w.grid->origin_m());
    grow(w.grid->origin_m() + w.grid->extent_m());
  }
  for (const auto& r : run.robots) {
    for (const auto& s : r.trace) grow(s.pose.position());
  }
  Frame f;
  const Vec2 ext = hi - lo;
  const double side = std::max({ext.x, ext.y, 1.0});
  f.ppm = std::clamp((max_side_px - 2 * f.margin_px) / side, 2.0, 400.0);
  f.lo = lo;
  f.width_px = std::ceil(ext.x * f.ppm + 2 * f.margin_px);
  f.height_px = std::ceil(ext.y * f.ppm + 2 * f.margin_px + 20);
  return f;
}

void SetRgb(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

void DrawGrid(cairo_t* cr, const Frame& f, const OccupancyGrid& g) {
  // Rasterise at the picture's scale: an output pixel is dark if any cell under it is occupied.
  const int w = std::max(1, static_cast<int>(std::ceil(g.extent_m().x * f.ppm)));
  const int h = std::max(1, static_cast<int>(std::ceil(g.extent_m().y * f.ppm)));
  cairo_surface_t* mask = cairo_image_surface_create(CAIRO_FORMAT_A8, w, h);
  unsigned char* data = cairo_image_surface_get_data(mask);
  const int stride = cairo_image_surface_get_stride(mask);
  const double cells_per_px = 1.0 / (f.ppm * g.resolution_m());
  for (int iy = 0; iy < g.height(); ++iy) {
    const int py = h - 1 - std::min(h - 1, static_cast<int>(iy / cells_per_px));
    for (int ix = 0; ix < g.width(); ++ix) {
      if (!g.Occupied(ix, iy)) continue;
      const int px = std::min(w - 1, static_cast<int>(ix / cells_per_px));
      data[py * stride + px] = 255;
    }
  }
  cairo_surface_mark_dirty(mask);
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  const Vec2 o = g.origin_m();
  cairo_mask_surface(cr, mask, f.X(o.x), f.Y(o.y + g.extent_m().y));
  cairo_surface_destroy(mask);
}

void DrawRobotWithBeams(cairo_t* cr, const Frame& f, const TraceSample& s,
                        const std::vector<TransducerPose>& tps, double cone_deg) {
  const double half = Angle::Degrees(cone_deg / 2).radians();
  for (std::size_t k = 0; k < tps.size() && k < s.ranges_m.size(); ++k) {
    const Vec2 p = s.pose.Transform(tps[k].position_m);
    const double th = s.pose.heading_rad + tps[k].heading_rad;
    const bool echo = k < s.echoes.size() && s.echoes[k];
    if (!echo) {
      // No echo: a short grey stub, so that maximum-range readings do not hide the picture.
      const Vec2 q = p + UnitFromAngle(th) * 0.3;
      cairo_move_to(cr, f.X(p.x), f.Y(p.y));
      cairo_line_to(cr, f.X(q.x), f.Y(q.y));
      cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.6);
      cairo_set_line_width(cr, 1.0);
      cairo_stroke(cr);
      continue;
    }
    const double r = s.ranges_m[k];
    cairo_move_to(cr, f.X(p.x), f.Y(p.y));
    for (int i = 0; i <= 8; ++i) {
      const double a = th - half + 2 * half * i / 8;
      const Vec2 q = p + UnitFromAngle(a) * r;
      cairo_line_to(cr, f.X(q.x), f.Y(q.y));
    }
    cairo_close_path(cr);
    cairo_set_source_rgba(cr, 1.0, 0.55, 0.0, 0.10);
    cairo_fill(cr);
    const Vec2 q = p + UnitFromAngle(th) * r;
    cairo_move_to(cr, f.X(p.x), f.Y(p.y));
    cairo_line_to(cr, f.X(q.x), f.Y(q.y));
    cairo_set_source_rgba(cr, 0.9, 0.4, 0.0, 0.8);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  Vec2 c[4];
  OrientedBox{s.pose, kP3atLength_m / 2, kP3atWidth_m / 2}.Corners(c);
  cairo_move_to(cr, f.X(c[0].x), f.Y(c[0].y));
  for (int i = 1; i < 4; ++i) cairo_line_to(cr, f.X(c[i].x), f.Y(c[i].y));
  cairo_close_path(cr);
  cairo_set_source_rgba(cr, 0.85, 0.1, 0.1, 0.35);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.0, 0.0);
  cairo_set_line_width(cr, 1.2);
  cairo_stroke(cr);
}

/// Boxes: filled; sudden ones dashed and lighter.
void DrawBoxes(cairo_t* cr, const Frame& f, const World& w) {
  for (const Box& b : w.boxes) {
    Vec2 c[4];
    b.Footprint().Corners(c);
    cairo_move_to(cr, f.X(c[0].x), f.Y(c[0].y));
    for (int i = 1; i < 4; ++i) cairo_line_to(cr, f.X(c[i].x), f.Y(c[i].y));
    cairo_close_path(cr);
    const bool sudden = std::isfinite(b.appear_s);
    SetRgb(cr, b.color, sudden ? 0.25 : 0.7);
    cairo_fill_preserve(cr);
    SetRgb(cr, b.color);
    if (sudden) {
      const double dash[] = {4.0, 3.0};
      cairo_set_dash(cr, dash, 2, 0);
    }
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

void DrawWalls(cairo_t* cr, const Frame& f, const World& w) {
  cairo_set_line_width(cr, std::max(2.0, 0.05 * f.ppm));
  for (const Wall& wall : w.walls) {
    if (wall.box >= 0) continue;
    cairo_move_to(cr, f.X(wall.segment.a.x), f.Y(wall.segment.a.y));
    cairo_line_to(cr, f.X(wall.segment.b.x), f.Y(wall.segment.b.y));
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_stroke(cr);
  }
}

/// Doors: a green line across the gap.
void DrawDoors(cairo_t* cr, const Frame& f, const World& w) {
  for (const Door& d : w.doors) {
    const Vec2 a = d.center - d.along * (d.width_m / 2), b = d.center + d.along * (d.width_m / 2);
    cairo_move_to(cr, f.X(a.x), f.Y(a.y));
    cairo_line_to(cr, f.X(b.x), f.Y(b.y));
    cairo_set_source_rgba(cr, 0.1, 0.7, 0.2, 0.8);
    const double dash[] = {3.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

/// Landmarks: two blue discs drawn just in front of their wall.
void DrawLandmarks(cairo_t* cr, const Frame& f, const World& w) {
  for (const Landmark& lm : w.landmarks) {
    for (Vec2 c : {lm.LeftCircle(), lm.RightCircle()}) {
      const Vec2 p = c + lm.facing * lm.radius_m;
      cairo_arc(cr, f.X(p.x), f.Y(p.y), std::max(3.0, lm.radius_m * f.ppm), 0, 2 * kPi);
      SetRgb(cr, lm.color);
      cairo_fill(cr);
    }
  }
}

/// Marked points (e.g. the visual sonar's feet).
void DrawMarks(cairo_t* cr, const Frame& f, const std::vector<Vec2>& marks_m) {
  cairo_set_source_rgba(cr, 0.0, 0.55, 0.55, 0.8);
  for (const Vec2& p : marks_m) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    cairo_arc(cr, f.X(p.x), f.Y(p.y), 2.0, 0, 2 * kPi);
    cairo_fill(cr);
  }
}

/// Each robot's path, and (for up to 16 robots) the robot with its beams at intervals.
void DrawPaths(cairo_t* cr, const Frame& f, const RunResult& run,
               const std::vector<TransducerPose>& tps, const TrajectoryPictureOptions& o) {
  static const Rgb kPathColors[] = {{30, 90, 200}, {200, 40, 140}, {20, 150, 120}, {150, 100, 20}};
  for (std::size_t ri = 0; ri < run.robots.size(); ++ri) {
    const auto& trace = run.robots[ri].trace;
    if (trace.empty()) continue;
    if (o.cones_every_s > 0 && run.robots.size() <= 16) {
      double next = 0.0;
      for (const auto& s : trace) {
        if (s.t_s + 1e-9 >= next) {
          DrawRobotWithBeams(cr, f, s, tps, o.cone_deg);
          next += o.cones_every_s;
        }
      }
      DrawRobotWithBeams(cr, f, trace.back(), tps, o.cone_deg);
    }
    cairo_move_to(cr, f.X(trace[0].pose.x_m), f.Y(trace[0].pose.y_m));
    for (const auto& s : trace) cairo_line_to(cr, f.X(s.pose.x_m), f.Y(s.pose.y_m));
    SetRgb(cr, kPathColors[ri % 4]);
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
  }
}

/// The title (if any) at the top and a 1 m scale bar at the bottom.
void DrawTitleAndScale(cairo_t* cr, const Frame& f, const std::string& title) {
  if (!title.empty()) {
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 14);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, f.margin_px, 18);
    cairo_show_text(cr, title.c_str());
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2);
  const double y = f.height_px - 10;
  cairo_move_to(cr, f.margin_px, y);
  cairo_line_to(cr, f.margin_px + f.ppm, y);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 11);
  cairo_move_to(cr, f.margin_px + f.ppm + 5, y + 4);
  cairo_show_text(cr, "1 m");
}

void Draw(cairo_t* cr, const Frame& f, const World& w, const RunResult& run,
          const std::vector<TransducerPose>& tps, const TrajectoryPictureOptions& o) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (w.grid) DrawGrid(cr, f, *w.grid);
  DrawBoxes(cr, f, w);
  DrawWalls(cr, f, w);
  DrawDoors(cr, f, w);
  DrawLandmarks(cr, f, w);
  DrawMarks(cr, f, o.marks_m);
  DrawPaths(cr, f, run, tps, o);
  DrawTitleAndScale(cr, f, o.title);
}

}  // namespace

void WriteTrajectoryPictures(const World& world, const RunResult& run,
                             const std::vector<TransducerPose>& transducers,
                             const TrajectoryPictureOptions& options,
                             const std::filesystem::path& png, const std::filesystem::path& svg) {
  options.Validate();
  const Frame f = MakeFrame(world, run, options.max_side_px);
  auto draw = [&](cairo_t* cr) { Draw(cr, f, world, run, transducers, options); };
  if (!png.empty()) {
    viz_internal::WritePng(png, static_cast<int>(f.width_px), static_cast<int>(f.height_px), draw);
  }
  if (!svg.empty()) viz_internal::WriteSvg(svg, f.width_px, f.height_px, draw);
}

}  // namespace sv
