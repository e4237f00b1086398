#include "sonarvision/sim/point_grid.h"

#include <algorithm>
#include <cmath>

#include "sonarvision/core/error.h"

namespace sv {
namespace {
constexpr int kMaxCellsPerAxis = 4096;
constexpr double kMinCell_m = 0.05;
// Widening of a query's square of cells: far above the rounding of coordinates in metres.
constexpr double kQueryPad_m = 1e-6;
}  // namespace

PointGrid::PointGrid(std::vector<Vec2> points, double reach_m)
    : points_(std::move(points)), reach_m_(reach_m), reach2_(reach_m * reach_m) {
  SV_CHECK(reach_m >= 0.0);
  SV_CHECK(points_.size() < std::uint32_t(-1));
  Vec2 hi = points_.empty() ? Vec2{} : points_.front();
  lo_ = hi;
  for (const Vec2& p : points_) {
    lo_ = {std::min(lo_.x, p.x), std::min(lo_.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const Vec2 ext = hi - lo_;
  cell_m_ = std::max(
      {reach_m, kMinCell_m, ext.x / (kMaxCellsPerAxis - 1), ext.y / (kMaxCellsPerAxis - 1)});
  nx_ = std::clamp(static_cast<int>(ext.x / cell_m_) + 1, 1, kMaxCellsPerAxis);
  ny_ = std::clamp(static_cast<int>(ext.y / cell_m_) + 1, 1, kMaxCellsPerAxis);
  const std::size_t ncell = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cell_start_.assign(ncell + 1, 0);
  cell_items_.resize(points_.size());
  auto cell_of = [&](Vec2 p) {
    return static_cast<std::size_t>(CellOf(p.y - lo_.y, cell_m_, ny_)) *
               static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(CellOf(p.x - lo_.x, cell_m_, nx_));
  };
  for (const Vec2& p : points_) ++cell_start_[cell_of(p) + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t i = 0; i < points_.size(); ++i) cell_items_[fill[cell_of(points_[i])]++] = i;
}

int PointGrid::CellOf(double v, double cell_m, int n) {
  // Clamped as a double first: a far-away query must not overflow the int.
  return static_cast<int>(std::clamp(v / cell_m, 0.0, double(n - 1)));
}

void PointGrid::Within(Vec2 center, std::vector<Vec2>* out) const {
  out->clear();
  if (points_.empty()) return;
  const double r = reach_m_ + kQueryPad_m;
  const int x0 = CellOf(center.x - r - lo_.x, cell_m_, nx_);
  const int x1 = CellOf(center.x + r - lo_.x, cell_m_, nx_);
  const int y0 = CellOf(center.y - r - lo_.y, cell_m_, ny_);
  const int y1 = CellOf(center.y + r - lo_.y, cell_m_, ny_);
  // At most 3 x 3 cells: gather the indices in reach, then restore the points' order.
  std::vector<std::uint32_t>& found = found_;
  found.clear();
  int cells_used = 0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::size_t c =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
      const std::size_t before = found.size();
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const std::uint32_t i = cell_items_[k];
        const Vec2 d = points_[i] - center;
        if (Dot(d, d) <= reach2_) found.push_back(i);
      }
      cells_used += found.size() > before;
    }
  }
  // One cell's indices are already ascending.
  if (cells_used > 1) std::sort(found.begin(), found.end());
  for (std::uint32_t i : found) out->push_back(points_[i]);
}

std::size_t PointGrid::MemoryBytes() const {
  return points_.capacity() * sizeof(Vec2) +
         (cell_start_.capacity() + cell_items_.capacity() + found_.capacity()) *
             sizeof(std::uint32_t);
}

}  // namespace sv
