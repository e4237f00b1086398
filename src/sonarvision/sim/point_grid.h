#pragma once
// A uniform-grid index over points for one fixed query radius: which points lie within reach_m
// of a place, in the order the points were given. The simulator keeps the wall ends and
// corners (the sonar's point reflectors) in one, so a firing looks only at those within its
// edge range instead of every one in the world.
//
// @code
//   PointGrid grid(wall_ends, /*reach_m=*/3.0);
//   std::vector<Vec2> near;
//   grid.Within(sonar_origin, &near);  // every end within 3 m, in wall_ends' order
// @endcode

#include <cstdint>
#include <vector>

#include "sonarvision/core/geometry.h"

namespace sv {

/// Points indexed in square cells no smaller than the query radius (a query visits at most
/// 3 x 3 cells). Queries keep scratch space inside the index, so one index serves one thread
/// at a time.
class PointGrid {
 public:
  /// Indexes `points` for queries of radius reach_m (>= 0).
  PointGrid(std::vector<Vec2> points, double reach_m);
  PointGrid() : PointGrid({}, 0.0) {}

  /// Replaces *out with the points p for which Dot(p - center, p - center) <= reach_m^2 (the
  /// square computed as reach_m * reach_m), in their order in the constructor's `points`.
  void Within(Vec2 center, std::vector<Vec2>* out) const;

  const std::vector<Vec2>& points() const { return points_; }
  double reach_m() const { return reach_m_; }
  double cell_m() const { return cell_m_; }
  std::size_t MemoryBytes() const;

 private:
  /// The cell column or row of coordinate v (relative to lo along that axis), clamped.
  static int CellOf(double v, double cell_m, int n);

  std::vector<Vec2> points_;
  double reach_m_ = 0.0;
  double reach2_ = 0.0;
  double cell_m_ = 1.0;
  Vec2 lo_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> cell_start_;     // CSR offsets, nx*ny+1
  std::vector<std::uint32_t> cell_items_;     // point indices, ascending within a cell
  mutable std::vector<std::uint32_t> found_;  // a query's indices in reach
};

}  // namespace sv
