#include "sonarvision/sim/segment_grid.h"

#include <algorithm>
#include <cmath>

namespace sv {

SegmentGrid::SegmentGrid(std::vector<IndexedSegment> segments, double cell_m)
    : segments_(std::move(segments)) {
  Vec2 lo{0, 0}, hi{1, 1};
  if (!segments_.empty()) {
    lo = hi = segments_[0].segment.a;
    for (const auto& s : segments_) {
      for (Vec2 p : {s.segment.a, s.segment.b}) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
      }
    }
  }
  lo = lo - Vec2{0.5, 0.5};
  hi = hi + Vec2{0.5, 0.5};
  const Vec2 ext = hi - lo;
  if (cell_m <= 0.0) {
    const double area = ext.x * ext.y;
    cell_m = std::clamp(std::sqrt(area / std::max<std::size_t>(1, segments_.size())), 0.25, 4.0);
  }
  // Keep the cell count bounded (hostile or huge worlds).
  while ((ext.x / cell_m) * (ext.y / cell_m) > 4e6) cell_m *= 2.0;
  cell_m_ = cell_m;
  lo_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y / cell_m_)));

  // Two passes: count, then fill (CSR).
  const std::size_t ncell = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  std::vector<std::uint32_t> count(ncell + 1, 0);
  auto visit = [&](auto&& emit) {
    for (std::uint32_t i = 0; i < segments_.size(); ++i) {
      const Segment& s = segments_[i].segment;
      const int x0 = std::clamp(int((std::min(s.a.x, s.b.x) - lo_.x) / cell_m_), 0, nx_ - 1);
      const int x1 = std::clamp(int((std::max(s.a.x, s.b.x) - lo_.x) / cell_m_), 0, nx_ - 1);
      const int y0 = std::clamp(int((std::min(s.a.y, s.b.y) - lo_.y) / cell_m_), 0, ny_ - 1);
      const int y1 = std::clamp(int((std::max(s.a.y, s.b.y) - lo_.y) / cell_m_), 0, ny_ - 1);
      const double h = cell_m_ / 2 + 1e-6;
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
          const OrientedBox cell{
              {lo_.x + (x + 0.5) * cell_m_, lo_.y + (y + 0.5) * cell_m_, 0.0}, h, h};
          if (x0 == x1 || y0 == y1 || cell.IntersectsSegment(s)) {
            emit(static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
                     static_cast<std::size_t>(x),
                 i);
          }
        }
      }
    }
  };
  visit([&](std::size_t c, std::uint32_t) { ++count[c + 1]; });
  for (std::size_t c = 0; c < ncell; ++c) count[c + 1] += count[c];
  cell_start_ = count;
  cell_items_.resize(cell_start_.back());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  visit([&](std::size_t c, std::uint32_t i) { cell_items_[fill[c]++] = i; });
  stamp_.assign(segments_.size(), 0);
}

std::size_t SegmentGrid::MemoryBytes() const {
  return segments_.capacity() * sizeof(IndexedSegment) +
         cell_start_.capacity() * sizeof(std::uint32_t) +
         cell_items_.capacity() * sizeof(std::uint32_t) + stamp_.capacity() * sizeof(std::uint32_t);
}

std::optional<SurfaceHit> SegmentGrid::Cast(Vec2 origin, Vec2 dir, double max_range_m,
                                            double now_s) const {
  if (segments_.empty()) return std::nullopt;  // a map-only world: no cell walk
  double best = max_range_m;
  int best_i = -1;
  WalkCells(origin, dir, max_range_m, [&](std::size_t c, double, double t_out) {
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t i = cell_items_[k];
      const IndexedSegment& s = segments_[i];
      if (s.appear_s > now_s) continue;
      const double t = RaySegment(origin, dir, s.segment);
      if (t >= 0.0 && t < best) {
        best = t;
        best_i = static_cast<int>(i);
      }
    }
    // A hit within this cell cannot be beaten by a later cell.
    return best_i >= 0 && best <= t_out;
  });
  if (best_i < 0) return std::nullopt;
  const Segment& s = segments_[static_cast<std::size_t>(best_i)].segment;
  const Vec2 e = s.b - s.a;
  Vec2 n = Vec2{-e.y, e.x} * (1.0 / e.Norm());
  if (Dot(n, dir) > 0.0) n = -n;
  return SurfaceHit{best, n};
}

template <typename F>
void SegmentGrid::ForEachInRect(Vec2 lo, Vec2 hi, F&& f) const {
  const int x0 = std::clamp(int(std::floor((lo.x - lo_.x) / cell_m_)), 0, nx_ - 1);
  const int x1 = std::clamp(int(std::floor((hi.x - lo_.x) / cell_m_)), 0, nx_ - 1);
  const int y0 = std::clamp(int(std::floor((lo.y - lo_.y) / cell_m_)), 0, ny_ - 1);
  const int y1 = std::clamp(int(std::floor((hi.y - lo_.y) / cell_m_)), 0, ny_ - 1);
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::size_t c =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(x);
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const std::uint32_t i = cell_items_[k];
        if (stamp_[i] == epoch_) continue;
        stamp_[i] = epoch_;
        if (f(segments_[i])) return;
      }
    }
  }
}

bool SegmentGrid::Collides(const BoxTester& tester, double now_s) const {
  if (segments_.empty()) return false;
  const double r = tester.radius();
  const Vec2 c = tester.center();
  bool hit = false;
  ForEachInRect(c - Vec2{r, r}, c + Vec2{r, r}, [&](const IndexedSegment& s) {
    if (s.appear_s <= now_s && tester.IntersectsSegment(s.segment)) hit = true;
    return hit;
  });
  return hit;
}

bool SegmentGrid::CollidesWithBound(const BoxTester& tester, double margin_m, double now_s,
                                    double* bound_m) const {
  if (segments_.empty()) {
    *bound_m = margin_m;
    return false;
  }
  const double r = tester.radius(), reach = r + margin_m;
  const Vec2 c = tester.center();
  bool hit = false;
  double bound = margin_m;
  ForEachInRect(c - Vec2{reach, reach}, c + Vec2{reach, reach}, [&](const IndexedSegment& s) {
    if (s.appear_s > now_s) return false;
    // The footprint lies within r of its centre: a segment d away is at least d - r away.
    const double d = DistancePointSegment(c, s.segment);
    if (d < r && tester.IntersectsSegment(s.segment)) hit = true;
    bound = std::min(bound, std::max(0.0, d - r));
    return hit;
  });
  *bound_m = hit ? 0.0 : bound;
  return hit;
}

double SegmentGrid::Clearance(const BoxTester& tester, double radius_m, double now_s) const {
  if (segments_.empty()) return radius_m;
  const double r = tester.radius() + radius_m;
  const Vec2 c = tester.center();
  double best = radius_m;
  ForEachInRect(c - Vec2{r, r}, c + Vec2{r, r}, [&](const IndexedSegment& s) {
    if (s.appear_s <= now_s) best = std::min(best, tester.DistanceToSegment(s.segment));
    return best == 0.0;
  });
  return best;
}

std::optional<SurfaceHit> RayBox(Vec2 origin, Vec2 dir, const OrientedBox& box,
                                 double max_range_m) {
  SurfaceHit h;
  if (!BoxTester(box).Ray(origin, dir, max_range_m, &h.distance_m, &h.normal)) return std::nullopt;
  return h;
}

}  // namespace sv
