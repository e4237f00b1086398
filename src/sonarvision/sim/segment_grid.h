#pragma once
// A uniform-grid spatial index over wall segments, for ray casts and footprint queries whose
// cost grows with the cells a ray crosses, not with the number of walls.

#include <cstdint>
#include <limits>
#include <optional>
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

  std::vector<IndexedSegment> segments_;
  double cell_m_ = 1.0;
  Vec2 lo_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;  // CSR offsets, nx*ny+1
  std::vector<std::uint32_t> cell_items_;
  mutable std::vector<std::uint32_t> stamp_;  // per-segment visit marks for queries
  mutable std::uint32_t epoch_ = 0;
};

/// Ray/oriented-box intersection: distance along unit dir, and the face normal; nullopt on miss
/// or when the origin is inside the box.
std::optional<SurfaceHit> RayBox(Vec2 origin, Vec2 dir, const OrientedBox& box, double max_range_m);

}  // namespace sv
