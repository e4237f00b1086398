#pragma once
// A uniform-grid spatial index over wall segments, for ray casts and footprint queries whose
// cost grows with the cells a ray crosses, not with the number of walls. Queries keep visit
// marks inside the index, so one index serves one thread at a time.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/sim/occupancy_grid.h"

namespace sv {

/// A segment in the index, present from time appear_s on (boxes may appear suddenly).
struct IndexedSegment {
  Segment segment;
  double appear_s = -std::numeric_limits<double>::infinity();
};

class SegmentGrid {
 public:
  /// cell_m <= 0 picks a size giving about one segment per cell.
  explicit SegmentGrid(std::vector<IndexedSegment> segments, double cell_m = 0.0);

  /// Nearest segment present at now_s hit by the ray (unit dir) within max_range_m.
  std::optional<SurfaceHit> Cast(Vec2 origin, Vec2 dir, double max_range_m, double now_s) const;
  /// Every present segment the ray meets within max_range_m, nearest first, as
  /// f(distance_m, segment_index); f returns true to stop. Each segment is reported once.
  template <typename F>
  void ForEachHit(Vec2 origin, Vec2 dir, double max_range_m, double now_s, F&& f) const;
  const IndexedSegment& segment(std::size_t i) const { return segments_[i]; }

  /// True if any segment present at now_s meets the box.
  bool Collides(const BoxTester& box, double now_s) const;
  /// Collides(), and when there is no collision also a lower bound (at most margin_m) on the
  /// distance from the box to every present segment, in *bound_m.
  bool CollidesWithBound(const BoxTester& box, double margin_m, double now_s,
                         double* bound_m) const;
  bool Collides(const OrientedBox& box, double now_s) const {
    return Collides(BoxTester(box), now_s);
  }
  /// Distance from the box to the nearest present segment, searched up to radius_m.
  double Clearance(const BoxTester& box, double radius_m, double now_s) const;
  double Clearance(const OrientedBox& box, double radius_m, double now_s) const {
    return Clearance(BoxTester(box), radius_m, now_s);
  }

  std::size_t size() const { return segments_.size(); }
  double cell_m() const { return cell_m_; }
  std::size_t MemoryBytes() const;

 private:
  template <typename F>
  void ForEachInRect(Vec2 lo, Vec2 hi, F&& f) const;
  template <typename F>
  void WalkCells(Vec2 origin, Vec2 dir, double max_range_m, F&& visit) const;

  std::vector<IndexedSegment> segments_;
  double cell_m_ = 1.0;
  Vec2 lo_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;  // CSR offsets, nx*ny+1
  std::vector<std::uint32_t> cell_items_;
  mutable std::vector<std::uint32_t> stamp_;  // per-segment visit marks for queries
  mutable std::uint32_t epoch_ = 0;
};

template <typename F>
void SegmentGrid::WalkCells(Vec2 origin, Vec2 dir, double max_range_m, F&& visit) const {
  // Amanatides-Woo traversal in cell units; visit(cell, t_in, t_out) in metres, true = stop.
  const double inv = 1.0 / cell_m_;
  const double gx = (origin.x - lo_.x) * inv, gy = (origin.y - lo_.y) * inv;
  double t_enter = 0.0, t_exit = max_range_m * inv;
  const double o[2] = {gx, gy}, d[2] = {dir.x, dir.y}, hi[2] = {double(nx_), double(ny_)};
  for (int a = 0; a < 2; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < 0.0 || o[a] >= hi[a]) return;
    } else {
      double t0 = -o[a] / d[a], t1 = (hi[a] - o[a]) / d[a];
      if (t0 > t1) std::swap(t0, t1);
      t_enter = std::max(t_enter, t0);
      t_exit = std::min(t_exit, t1);
    }
  }
  if (t_enter > t_exit) return;
  const double inf = std::numeric_limits<double>::infinity();
  int ix = std::clamp(int(std::floor(gx + dir.x * t_enter)), 0, nx_ - 1);
  int iy = std::clamp(int(std::floor(gy + dir.y * t_enter)), 0, ny_ - 1);
  const int sx = dir.x > 0 ? 1 : -1, sy = dir.y > 0 ? 1 : -1;
  const double tdx = dir.x != 0.0 ? std::abs(1.0 / dir.x) : inf;
  const double tdy = dir.y != 0.0 ? std::abs(1.0 / dir.y) : inf;
  double tmx = dir.x != 0.0 ? ((sx > 0 ? ix + 1 - gx : ix - gx) / dir.x) : inf;
  double tmy = dir.y != 0.0 ? ((sy > 0 ? iy + 1 - gy : iy - gy) / dir.y) : inf;
  double t_in = t_enter;
  for (;;) {
    const double t_out = std::min({tmx, tmy, t_exit});
    const std::size_t c =
        static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(ix);
    if (visit(c, t_in * cell_m_, t_out * cell_m_)) return;
    if (t_out >= t_exit) return;
    if (tmx < tmy) {
      t_in = tmx;
      ix += sx;
      tmx += tdx;
      if (ix < 0 || ix >= nx_) return;
    } else {
      t_in = tmy;
      iy += sy;
      tmy += tdy;
      if (iy < 0 || iy >= ny_) return;
    }
  }
}

template <typename F>
void SegmentGrid::ForEachHit(Vec2 origin, Vec2 dir, double max_range_m, double now_s, F&& f) const {
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  // Hits are taken in the cell that holds their point, so cells visited in order give hits in
  // order once each cell's own hits are sorted.
  std::pair<double, std::uint32_t> found[64];
  WalkCells(origin, dir, max_range_m, [&](std::size_t c, double t_in, double t_out) {
    int nf = 0;
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t i = cell_items_[k];
      if (stamp_[i] == epoch_ || segments_[i].appear_s > now_s) continue;
      const double t = RaySegment(origin, dir, segments_[i].segment);
      if (t < 0.0 || t > max_range_m || t < t_in - 1e-9 || t > t_out + 1e-9) continue;
      stamp_[i] = epoch_;
      if (nf < 64) found[nf++] = {t, i};
    }
    std::sort(found, found + nf);
    for (int k = 0; k < nf; ++k) {
      if (f(found[k].first, static_cast<std::size_t>(found[k].second))) return true;
    }
    return false;
  });
}

/// Ray/oriented-box intersection: distance along unit dir, and the face normal; nullopt on miss
/// or when the origin is inside the box.
std::optional<SurfaceHit> RayBox(Vec2 origin, Vec2 dir, const OrientedBox& box, double max_range_m);

}  // namespace sv
