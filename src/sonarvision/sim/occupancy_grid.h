#pragma once
// An occupancy-grid floor plan (e.g. a ROS map_server map), stored as one bit per cell with an
// 8x8-cell block summary so rays skip empty space. A 140 m x 60 m plan at 2 cm is 21 M cells:
// 2.6 MB of bits.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "sonarvision/core/geometry.h"

namespace sv {

/// Where a ray met a surface: distance (m) and the surface normal (unit, facing the ray).
struct SurfaceHit {
  double distance_m = 0.0;
  Vec2 normal;
};

class OccupancyGrid {
 public:
  /// width x height cells of `resolution_m`; cell (0,0) has its lower-left corner at origin.
  OccupancyGrid(int width, int height, double resolution_m, Vec2 origin_m);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_m() const { return resolution_m_; }
  Vec2 origin_m() const { return origin_m_; }
  Vec2 extent_m() const { return {width_ * resolution_m_, height_ * resolution_m_}; }

  void Set(int ix, int iy, bool occupied);
  /// Out-of-map cells are free (rays leave the map and see nothing).
  bool Occupied(int ix, int iy) const {
    if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return false;
    const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) +
                          static_cast<std::size_t>(ix);
    return (bits_[i >> 6] >> (i & 63)) & 1u;
  }
  std::size_t OccupiedCount() const;

  /// First occupied cell along the ray (unit `dir`) within max_range_m, with a normal estimated
  /// from the occupancy around the hit cell.
  std::optional<SurfaceHit> Cast(Vec2 origin, Vec2 dir, double max_range_m) const;
  /// True if any occupied cell (as a solid square) overlaps the box.
  bool Collides(const BoxTester& box) const;
  bool Collides(const OrientedBox& box) const { return Collides(BoxTester(box)); }
  /// Distance from the box to the nearest occupied cell, searched up to `radius_m` (returns
  /// radius_m if none is nearer).
  double Clearance(const OrientedBox& box, double radius_m) const;
  /// The same, given BoxTester(box) (the same numbers, without building it again).
  double Clearance(const OrientedBox& box, const BoxTester& tester, double radius_m) const;
  /// Clearance() of a box that overlaps no occupied cell's square: the same number, from the
  /// occupied cells with a free 4-neighbour alone (another cell is always strictly nearer to
  /// such a box than a cell whose 4 neighbours are occupied; occupancy_grid.cc proves it).
  double ClearanceOutside(const OrientedBox& box, const BoxTester& tester, double radius_m) const;
  /// The surface normal Cast() reports at cell (ix, iy) for a ray along `dir` that entered it
  /// through the face with outward normal `face_normal`: perpendicular to the principal axis of
  /// the occupied cells of the 7x7 neighbourhood, facing the ray (`face_normal` where that axis
  /// is unclear).
  Vec2 EstimateNormal(int ix, int iy, Vec2 dir, Vec2 face_normal) const;
  /// A cheap lower bound on Clearance() from the block distance map (0 near anything).
  double ClearanceLowerBound(const BoxTester& box) const;
  std::size_t MemoryBytes() const;

 private:
  static constexpr int kBlockShift = 3;  // 8x8-cell blocks
  struct RayWalk;                        // one ray of Cast() (occupancy_grid.cc)
  /// Where block (bx, by) is kept in the per-block arrays (row-major).
  std::size_t BlockIndex(int bx, int by) const {
    return static_cast<std::size_t>(by) * static_cast<std::size_t>(blocks_x_) +
           static_cast<std::size_t>(bx);
  }
  /// The occupancy of block (bx, by): bit 8 * (iy & 7) + (ix & 7) is cell (ix, iy).
  std::uint64_t BlockBits(int bx, int by) const { return block_bits_[BlockIndex(bx, by)]; }
  bool BlockOccupied(int bx, int by) const { return BlockBits(bx, by) != 0; }
  /// Chebyshev distance, in blocks, from block (bx, by) to the nearest block holding an
  /// occupied cell (0 = this block; capped at 255). Recomputed lazily after Set().
  int BlockDistance(int bx, int by) const {
    if (block_dist_dirty_) ComputeBlockDistance();
    return block_dist_[BlockIndex(bx, by)];
  }
  void ComputeBlockDistance() const;
  /// Clearance()'s minimum lowered by the cells `bits` (of one block's) within [x0, x1] x
  /// [y0, y1].
  double BlockClearance(const OrientedBox& box, const BoxTester& tester, std::uint64_t bits, int x0,
                        int x1, int y0, int y1, double best) const;
  /// BlockBits(bx, by), or 0 for a block outside the map.
  std::uint64_t WindowBlock(int bx, int by) const {
    return bx < 0 || by < 0 || bx >= blocks_x_ || by >= blocks_y_ ? 0 : BlockBits(bx, by);
  }

  int width_, height_;
  double resolution_m_;
  Vec2 origin_m_;
  int blocks_x_, blocks_y_;
  std::vector<std::uint64_t> bits_;
  std::vector<std::uint64_t> block_bits_;  // each 8x8 block's cells, one bit each
  // Derived acceleration data (not thread-safe while the grid is being modified).
  mutable std::vector<std::uint8_t> block_dist_;
  mutable bool block_dist_dirty_ = true;

  /// Clearance(), or ClearanceOutside() when `edges_only`.
  double SearchClearance(const OrientedBox& box, const BoxTester& tester, double radius_m,
                         bool edges_only) const;
  /// The occupied cells of block (bx, by) with a free 4-neighbour (as BlockBits()).
  std::uint64_t BlockEdgeBits(int bx, int by) const;
};

/// Loads a ROS map_server map: a YAML file naming a PGM/PNG image, with resolution, origin,
/// negate, occupied_thresh, free_thresh and mode. Throws InputError naming file:line.
OccupancyGrid LoadRosMap(const std::filesystem::path& yaml_path);

/// OccupancyGrid::EstimateNormal() written from its description over Occupied(), cell by cell:
/// the same arithmetic and the same doubles (tested); the baseline of its benchmark.
Vec2 EstimateNormalEveryCell(const OccupancyGrid& g, int ix, int iy, Vec2 dir, Vec2 face_normal);

/// OccupancyGrid::Cast() as a plain cell-by-cell walk over Occupied() with
/// EstimateNormalEveryCell(): the same cell, face and normal, the distance within rounding
/// (tested); the baseline of its benchmark.
std::optional<SurfaceHit> CastCellByCell(const OccupancyGrid& g, Vec2 origin, Vec2 dir,
                                         double max_range_m);

}  // namespace sv
