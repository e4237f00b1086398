#include "sonarvision/sim/occupancy_grid.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>

#include "sonarvision/core/error.h"

namespace sv {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, Vec2 origin_m)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_m_(origin_m) {
  if (width <= 0 || height <= 0 || !(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw InputError("occupancy grid: size and resolution must be positive");
  }
  if (static_cast<double>(width) * height > 2e9) {
    throw InputError("occupancy grid: more than 2e9 cells");
  }
  blocks_x_ = (width + 7) >> kBlockShift;
  blocks_y_ = (height + 7) >> kBlockShift;
  bits_.assign((static_cast<std::size_t>(width) * static_cast<std::size_t>(height) + 63) / 64, 0);
  block_bits_.assign(static_cast<std::size_t>(blocks_x_) * static_cast<std::size_t>(blocks_y_), 0);
}

void OccupancyGrid::Set(int ix, int iy, bool occupied) {
  SV_CHECK(ix >= 0 && iy >= 0 && ix < width_ && iy < height_);
  const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) +
                        static_cast<std::size_t>(ix);
  const bool was = (bits_[i >> 6] >> (i & 63)) & 1u;
  if (was == occupied) return;
  std::uint64_t& block = block_bits_[BlockIndex(ix >> kBlockShift, iy >> kBlockShift)];
  const std::uint64_t in_block = std::uint64_t{1} << (((iy & 7) << 3) | (ix & 7));
  block_dist_dirty_ = true;
  if (occupied) {
    bits_[i >> 6] |= (std::uint64_t{1} << (i & 63));
    block |= in_block;
  } else {
    bits_[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
    block &= ~in_block;
  }
}

void OccupancyGrid::ComputeBlockDistance() const {
  // Two-pass chamfer transform with unit weights on all eight neighbours: the exact
  // Chebyshev distance to the nearest occupied block.
  const int W = blocks_x_, H = blocks_y_;
  block_dist_.assign(block_bits_.size(), 255);
  auto at = [&](int x, int y) -> std::uint8_t& { return block_dist_[BlockIndex(x, y)]; };
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (BlockOccupied(x, y)) at(x, y) = 0;
    }
  }
  auto relax = [&](int x, int y, int nx, int ny) {
    if (nx < 0 || ny < 0 || nx >= W || ny >= H) return;
    const int v = at(nx, ny) + 1;
    if (v < at(x, y)) at(x, y) = static_cast<std::uint8_t>(v);
  };
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      relax(x, y, x - 1, y);
      relax(x, y, x - 1, y - 1);
      relax(x, y, x, y - 1);
      relax(x, y, x + 1, y - 1);
    }
  }
  for (int y = H - 1; y >= 0; --y) {
    for (int x = W - 1; x >= 0; --x) {
      relax(x, y, x + 1, y);
      relax(x, y, x + 1, y + 1);
      relax(x, y, x, y + 1);
      relax(x, y, x - 1, y + 1);
    }
  }
  block_dist_dirty_ = false;
}

std::size_t OccupancyGrid::OccupiedCount() const {
  std::size_t n = 0;
  for (auto w : bits_) n += static_cast<std::size_t>(__builtin_popcountll(w));
  return n;
}

std::size_t OccupancyGrid::MemoryBytes() const {
  return (bits_.capacity() + block_bits_.capacity()) * sizeof(std::uint64_t) +
         block_dist_.capacity();
}

namespace {
/// Per 7-bit row pattern: number of set bits, sum and sum of squares of their offsets -3..3.
struct RowStats {
  int count[128], sum[128], sum2[128];
  RowStats() {
    for (int m = 0; m < 128; ++m) {
      count[m] = sum[m] = sum2[m] = 0;
      for (int k = 0; k < 7; ++k) {
        if ((m >> k) & 1) {
          ++count[m];
          sum[m] += k - 3;
          sum2[m] += (k - 3) * (k - 3);
        }
      }
    }
  }
};
const RowStats kRowStats;
}  // namespace

Vec2 OccupancyGrid::EstimateNormal(int ix, int iy, Vec2 dir, Vec2 face_normal) const {
  // The surface direction is the principal axis of the occupied cells in the 7x7 neighbourhood
  // of the hit (a thin line or the edge of a filled region alike); the normal is perpendicular,
  // facing the ray.
  // The sums are integers (at most 49 * 9), summed exactly as ints and converted once.
  int in = 0, isx = 0, isy = 0, isxx = 0, isyy = 0, isxy = 0;
  // The window [ix - 3, ix + 3] x [iy - 3, iy + 3] lies in the 2x2 blocks from (bx, by).
  const int x0 = ix - 3, bx = x0 >> kBlockShift, by = (iy - 3) >> kBlockShift;
  const std::uint64_t w[2][2] = {{WindowBlock(bx, by), WindowBlock(bx + 1, by)},
                                 {WindowBlock(bx, by + 1), WindowBlock(bx + 1, by + 1)}};
  for (int dy = -3; dy <= 3; ++dy) {
    const int y = iy + dy, r = (y >> kBlockShift) - by, row = (y & 7) << 3;
    const unsigned m = static_cast<unsigned>(
        ((((w[r][0] >> row) & 0xffu) | (((w[r][1] >> row) & 0xffu) << 8)) >> (x0 & 7)) & 0x7fu);
    if (m == 0) continue;
    const int c = kRowStats.count[m];
    in += c;
    isx += kRowStats.sum[m];
    isxx += kRowStats.sum2[m];
    isy += c * dy;
    isyy += c * dy * dy;
    isxy += dy * kRowStats.sum[m];
  }
  if (in < 3) return face_normal;
  const double n = in, sx = isx, sy = isy, sxx = isxx, syy = isyy, sxy = isxy;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
  // Eigen-decomposition of the 2x2 covariance.
  const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l1 = tr / 2 + disc, l2 = tr / 2 - disc;
  if (l1 < 1.5 * std::max(l2, 1e-12)) return face_normal;  // no clear direction (corner, blob)
  Vec2 t = std::abs(cxy) > 1e-12 ? Vec2{l1 - cyy, cxy} : (cxx >= cyy ? Vec2{1, 0} : Vec2{0, 1});
  t = t * (1.0 / t.Norm());
  Vec2 normal{-t.y, t.x};
  if (Dot(normal, dir) > 0.0) normal = -normal;
  return normal;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Clips the ray o + t d (cell units) to the map [0, hi) on both axes: narrows [t_enter, t_exit]
/// and sets enter_axis to the axis whose map edge the ray enters through. False if the ray
/// misses the map.
inline bool ClipToMap(const double o[2], const double d[2], const double hi[2], double& t_enter,
                      double& t_exit, int& enter_axis) {
  for (int a = 0; a < 2; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < 0.0 || o[a] >= hi[a]) return false;
    } else {
      double t0 = (0.0 - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
      if (t0 > t1) std::swap(t0, t1);
      if (t0 > t_enter) {
        t_enter = t0;
        enter_axis = a;
      }
      t_exit = std::min(t_exit, t1);
    }
  }
  return !(t_enter > t_exit);
}

struct Cell {  // a cell's column and row
  int x, y;
};

/// The cell at length t along the ray g + t dir (cell units), clamped to a w x h map. The ray
/// lies within the map there, so a coordinate is never far below 0: truncation and floor()
/// differ only on (-1, 0), which both clamp to 0.
inline Cell CellAt(double gx, double gy, Vec2 dir, double t, int w, int h) {
  return {std::clamp(static_cast<int>(std::max(gx + dir.x * t, -1.0)), 0, w - 1),
          std::clamp(static_cast<int>(std::max(gy + dir.y * t, -1.0)), 0, h - 1)};
}

}  // namespace

/// One ray in cell units (g = (p - origin) / resolution), for Cast()'s two-level DDA.
struct OccupancyGrid::RayWalk {
  const OccupancyGrid& grid;
  Vec2 dir;
  double gx, gy;    // the ray's origin
  int sx, sy;       // its step direction on each axis
  double tdx, tdy;  // the ray length across one cell on each axis

  RayWalk(const OccupancyGrid& g, Vec2 d, double gx0, double gy0)
      : grid(g),
        dir(d),
        gx(gx0),
        gy(gy0),
        sx(d.x > 0 ? 1 : -1),
        sy(d.y > 0 ? 1 : -1),
        tdx(d.x != 0.0 ? std::abs(1.0 / d.x) : kInf),
        tdy(d.y != 0.0 ? std::abs(1.0 / d.y) : kInf) {}

  /// Where the ray leaves cell or block i, n cells wide, along x (infinity if it never does).
  double ExitX(int i, int n) const {
    return dir.x != 0.0 ? ((sx > 0 ? (i + 1) * n - gx : i * n - gx) / dir.x) : kInf;
  }
  double ExitY(int i, int n) const {
    return dir.y != 0.0 ? ((sy > 0 ? (i + 1) * n - gy : i * n - gy) / dir.y) : kInf;
  }
  /// The cell at ray length t, clamped to the map.
  Cell At(double t) const { return CellAt(gx, gy, dir, t, grid.width_, grid.height_); }
  /// The outward normal of the face the ray crosses on a step along `axis` (0: x, 1: y; -1:
  /// none, the zero vector).
  Vec2 Face(int axis) const {
    return axis == 0 ? Vec2{double(-sx), 0.0} : axis == 1 ? Vec2{0.0, double(-sy)} : Vec2{};
  }
  /// The cell walk inside block (bx, by) from t_in to t_out, entered by a step along
  /// `entry_axis` (Face()): true, with `hit` set, at the first occupied cell; false if the ray
  /// leaves the block without one.
  bool WalkBlock(int bx, int by, double t_in, double t_out, int entry_axis, SurfaceHit* hit) const {
    const Cell c = At(t_in);
    int ix = std::clamp(c.x, bx << kBlockShift,
                        std::min(grid.width_ - 1, ((bx + 1) << kBlockShift) - 1));
    int iy = std::clamp(c.y, by << kBlockShift,
                        std::min(grid.height_ - 1, ((by + 1) << kBlockShift) - 1));
    double tmx = ExitX(ix, 1), tmy = ExitY(iy, 1);
    double t = t_in;
    // The block's cells in a register (cells outside the map are never set); k is the current
    // cell's bit, nx and ny the steps left on each axis before the ray leaves the block.
    const std::uint64_t bits = grid.BlockBits(bx, by);
    int k = ((iy & 7) << 3) | (ix & 7);
    int nx = sx > 0 ? 7 - (ix & 7) : (ix & 7), ny = sy > 0 ? 7 - (iy & 7) : (iy & 7);
    int axis = -1;  // the axis of the last step (-1: none yet, the cell of entry)
    for (;;) {
      if ((bits >> k) & 1u) {
        Vec2 f = Face(axis < 0 ? entry_axis : axis);
        if (f.x == 0.0 && f.y == 0.0) f = -dir;  // the ray starts inside an occupied cell
        const int hx = (bx << kBlockShift) | (k & 7), hy = (by << kBlockShift) | (k >> 3);
        *hit = SurfaceHit{t * grid.resolution_m_, grid.EstimateNormal(hx, hy, dir, f)};
        return true;
      }
      if (tmx < tmy) {
        t = tmx;
        tmx += tdx;
        if (nx-- == 0) return false;
        k += sx;
        axis = 0;
      } else {
        t = tmy;
        tmy += tdy;
        if (ny-- == 0) return false;
        k += 8 * sy;
        axis = 1;
      }
      if (t >= t_out) return false;
    }
  }
};

std::optional<SurfaceHit> OccupancyGrid::Cast(Vec2 origin, Vec2 dir, double max_range_m) const {
  // Two-level DDA in cell units (g = (p - origin) / resolution): an incremental walk over 8x8
  // blocks, descending to a cell walk only inside blocks that hold an occupied cell.
  const double inv_res = 1.0 / resolution_m_;
  const double gx = (origin.x - origin_m_.x) * inv_res, gy = (origin.y - origin_m_.y) * inv_res;
  double t_enter = 0.0, t_exit = max_range_m * inv_res;
  const double o[2] = {gx, gy}, d[2] = {dir.x, dir.y}, hi[2] = {double(width_), double(height_)};
  int enter_axis = -1;
  if (!ClipToMap(o, d, hi, t_enter, t_exit, enter_axis)) return std::nullopt;

  const RayWalk r(*this, dir, gx, gy);
  const int sx = r.sx, sy = r.sy;
  constexpr int kB = 1 << kBlockShift;
  const double tdbx = r.tdx * kB, tdby = r.tdy * kB;

  const Cell c0 = r.At(t_enter);
  int bx = c0.x >> kBlockShift, by = c0.y >> kBlockShift;
  double tbx = r.ExitX(bx, kB), tby = r.ExitY(by, kB);
  bool exits_known = true;  // false after a jump, until a block walk needs tbx and tby
  int face = enter_axis;    // the axis of the step into the current block (Face())
  double t_in = t_enter;
  if (block_dist_dirty_) ComputeBlockDistance();
  const std::uint8_t* dist = block_dist_.data();
  std::ptrdiff_t b = static_cast<std::ptrdiff_t>(BlockIndex(bx, by));
  const std::ptrdiff_t row_step = sy * static_cast<std::ptrdiff_t>(blocks_x_);
  for (;;) {
    // Far from anything: jump (D - 1) blocks at once, then restart the block walk there.
    const int D = dist[b];
    if (D >= 3) {
      t_in += (D - 1) * kB;
      if (t_in >= t_exit) return std::nullopt;
      const Cell c = r.At(t_in);
      bx = c.x >> kBlockShift;
      by = c.y >> kBlockShift;
      b = static_cast<std::ptrdiff_t>(BlockIndex(bx, by));
      exits_known = false;
      face = -1;
      continue;
    }
    if (!exits_known) {
      tbx = r.ExitX(bx, kB);
      tby = r.ExitY(by, kB);
      exits_known = true;
    }
    const double t_out = std::min(std::min(tbx, tby), t_exit);
    if (D == 0) {  // the block holds an occupied cell
      SurfaceHit hit;
      if (r.WalkBlock(bx, by, t_in, t_out, face, &hit)) return hit;
    }
    if (t_out >= t_exit) return std::nullopt;
    if (tbx < tby) {
      t_in = tbx;
      tbx += tdbx;
      bx += sx;
      b += sx;
      face = 0;
      if (bx < 0 || bx >= blocks_x_) return std::nullopt;
    } else {
      t_in = tby;
      tby += tdby;
      by += sy;
      b += row_step;
      face = 1;
      if (by < 0 || by >= blocks_y_) return std::nullopt;
    }
  }
}

bool OccupancyGrid::Collides(const BoxTester& box) const {
  const double inv = 1.0 / resolution_m_;
  const Vec2 c = box.center() - origin_m_;
  {
    // Fast path: every block the bounding circle's square touches is farther than it from
    // anything.
    const double r = box.radius();
    const int x0 = std::max(0, static_cast<int>(std::floor((c.x - r) * inv)));
    const int x1 = std::min(width_ - 1, static_cast<int>(std::floor((c.x + r) * inv)));
    const int y0 = std::max(0, static_cast<int>(std::floor((c.y - r) * inv)));
    const int y1 = std::min(height_ - 1, static_cast<int>(std::floor((c.y + r) * inv)));
    if (x0 > x1 || y0 > y1) return false;
    const int bx = ((x0 + x1) / 2) >> kBlockShift, by = ((y0 + y1) / 2) >> kBlockShift;
    const int span = std::max(x1 - x0, y1 - y0) / (1 << kBlockShift) + 2;
    if (BlockDistance(bx, by) > span) return false;
  }
  // The cells a square can overlap lie in the box's axis-aligned bounds (IntersectsAxisSquare()
  // rejects every other one on the world axes); the margin is far above rounding.
  constexpr double kMargin_m = 1e-6;
  double ex = 0.0, ey = 0.0;
  for (int i = 0; i < 4; ++i) {
    ex = std::max(ex, std::abs(box.corners()[i].x - box.center().x));
    ey = std::max(ey, std::abs(box.corners()[i].y - box.center().y));
  }
  ex += kMargin_m;
  ey += kMargin_m;
  const int x0 = std::max(0, static_cast<int>(std::floor((c.x - ex) * inv)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::floor((c.x + ex) * inv)));
  const int y0 = std::max(0, static_cast<int>(std::floor((c.y - ey) * inv)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::floor((c.y + ey) * inv)));
  if (x0 > x1 || y0 > y1) return false;
  // The occupied cells of those bounds, block by block from the block bits; a block whose
  // square (widened by the margin) the box misses holds no cell it overlaps.
  const double h = resolution_m_ / 2;
  constexpr int kB = 1 << kBlockShift;
  const double block_half = kB * h + kMargin_m;
  for (int by = y0 >> kBlockShift; by <= (y1 >> kBlockShift); ++by) {
    const int ry0 = std::max(y0, by << kBlockShift), ry1 = std::min(y1, (by << kBlockShift) + 7);
    const double my = origin_m_.y + (by * kB + kB / 2) * resolution_m_;
    for (int bx = x0 >> kBlockShift; bx <= (x1 >> kBlockShift); ++bx) {
      const std::uint64_t bits = BlockBits(bx, by);
      if (bits == 0) continue;
      if (!box.IntersectsAxisSquare({origin_m_.x + (bx * kB + kB / 2) * resolution_m_, my},
                                    block_half)) {
        continue;
      }
      const int cx0 = std::max(x0, bx << kBlockShift) & 7;
      const int cx1 = std::min(x1, (bx << kBlockShift) + 7) & 7;
      const unsigned columns = ((2u << cx1) - 1) & ~((1u << cx0) - 1);
      for (int iy = ry0; iy <= ry1; ++iy) {
        unsigned m = static_cast<unsigned>(bits >> ((iy & 7) << 3)) & columns;
        while (m != 0) {
          const int ix = (bx << kBlockShift) + __builtin_ctz(m);
          m &= m - 1;
          const Vec2 cell{origin_m_.x + (ix + 0.5) * resolution_m_,
                          origin_m_.y + (iy + 0.5) * resolution_m_};
          if (box.IntersectsAxisSquare(cell, h)) return true;
        }
      }
    }
  }
  return false;
}

double OccupancyGrid::ClearanceLowerBound(const BoxTester& box) const {
  // Any occupied block is at least D - 1 whole blocks away from the centre's block.
  const Vec2 c = (box.center() - origin_m_) * (1.0 / resolution_m_);
  const int ix = static_cast<int>(std::floor(c.x)), iy = static_cast<int>(std::floor(c.y));
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return 0.0;
  const int D = BlockDistance(ix >> kBlockShift, iy >> kBlockShift);
  return std::max(0.0, (D - 1) * (1 << kBlockShift) * resolution_m_ - box.radius());
}

double OccupancyGrid::Clearance(const OrientedBox& box, double radius_m) const {
  return Clearance(box, BoxTester(box), radius_m);
}

double OccupancyGrid::Clearance(const OrientedBox& box, const BoxTester& tester,
                                double radius_m) const {
  // The minimum over the occupied cells of the search square of max(0, |cell centre - box| -
  // res / 2), starting from radius_m. A block or cell whose lower bound exceeds the best so far
  // (by far more than rounding) is passed over: the minimum is over the same values as a visit
  // of every cell, so it is the same number.
  const double r = box.BoundingRadius() + radius_m;
  const double inv = 1.0 / resolution_m_;
  const Vec2 c = box.pose.position() - origin_m_;
  const int x0 = std::max(0, static_cast<int>(std::floor((c.x - r) * inv)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::floor((c.x + r) * inv)));
  const int y0 = std::max(0, static_cast<int>(std::floor((c.y - r) * inv)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::floor((c.y + r) * inv)));
  double best = radius_m;
  // A block's cell centres lie within `spread` of its middle, and a point's distance to the box
  // changes no faster than the point moves.
  constexpr int kB = 1 << kBlockShift;
  const double h = resolution_m_ / 2, spread = (kB - 1) * resolution_m_ * std::sqrt(0.5);
  const double reach = tester.radius() + h;  // a cell nearer than best lies within best + reach
  for (int by = y0 >> kBlockShift; by <= (y1 >> kBlockShift); ++by) {
    const double my = origin_m_.y + (by * kB + kB / 2) * resolution_m_;
    // Every cell centre of the block row is farther than best + reach from the box's centre.
    if (std::abs(my - box.pose.y_m) - (kB - 1) * h - reach > best + 1e-9) continue;
    for (int bx = x0 >> kBlockShift; bx <= (x1 >> kBlockShift); ++bx) {
      const int D = BlockDistance(bx, by);
      if (D != 0) {
        // Neither this block nor the D - 1 after it on the row holds an occupied cell.
        bx += D - 1;
        continue;
      }
      const Vec2 l = tester.ToLocal({origin_m_.x + (bx * kB + kB / 2) * resolution_m_, my});
      const double ex = std::max(0.0, std::abs(l.x) - box.half_length_m);
      const double ey = std::max(0.0, std::abs(l.y) - box.half_width_m);
      if (std::sqrt(ex * ex + ey * ey) - spread - h > best + 1e-9) continue;
      best = BlockClearance(box, tester, std::max(x0, bx * kB), std::min(x1, bx * kB + kB - 1),
                            std::max(y0, by * kB), std::min(y1, by * kB + kB - 1), best);
    }
  }
  return best;
}

double OccupancyGrid::BlockClearance(const OrientedBox& box, const BoxTester& tester, int x0,
                                     int x1, int y0, int y1, double best) const {
  // [x0, x1] x [y0, y1] lies in one block: its rows come from the block's bits.
  const double h = resolution_m_ / 2;
  const std::uint64_t bits = BlockBits(x0 >> kBlockShift, y0 >> kBlockShift);
  const std::uint64_t row_mask = (std::uint64_t{1} << (x1 - x0 + 1)) - 1;
  for (int iy = y0; iy <= y1; ++iy) {
    std::uint64_t m = (bits >> (((iy & 7) << 3) | (x0 & 7))) & row_mask;
    while (m != 0) {
      const int ix = x0 + __builtin_ctzll(m);
      m &= m - 1;
      const Vec2 p{origin_m_.x + (ix + 0.5) * resolution_m_,
                   origin_m_.y + (iy + 0.5) * resolution_m_};
      const Vec2 l = tester.ToLocal(p);
      const double dx = std::max(0.0, std::abs(l.x) - box.half_length_m);
      const double dy = std::max(0.0, std::abs(l.y) - box.half_width_m);
      // hypot(dx, dy) - h > best for certain: the cell cannot lower the minimum.
      const double q = best + h;
      if (dx * dx + dy * dy > q * q * (1.0 + 1e-9)) continue;
      best = std::min(best, std::max(0.0, std::hypot(dx, dy) - resolution_m_ / 2));
    }
  }
  return best;
}

namespace {
[[noreturn]] void MapError(const std::filesystem::path& file, const YAML::Mark& m,
                           const std::string& what) {
  throw InputError(file.string() + ":" + std::to_string(m.line + 1) + ":" +
                   std::to_string(m.column + 1) + ": " + what);
}

double MapNumber(const std::filesystem::path& file, const YAML::Node& n, const char* key) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) MapError(file, n.Mark(), std::string(key) + ": must be finite");
    return v;
  } catch (const YAML::Exception&) {
    MapError(file, n.Mark(), std::string(key) + ": expected a number");
  }
}

/// The map file's YAML: a mapping of known keys with image, resolution and origin present.
YAML::Node LoadMapYaml(const std::filesystem::path& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path.string());
  } catch (const YAML::BadFile&) {
    throw InputError(yaml_path.string() + ": cannot open map file");
  } catch (const YAML::ParserException& e) {
    MapError(yaml_path, e.mark, e.msg);
  }
  if (!root.IsMap()) MapError(yaml_path, root.Mark(), "a map file must be a YAML mapping");
  static const std::set<std::string> kKeys = {"image",           "resolution",  "origin", "negate",
                                              "occupied_thresh", "free_thresh", "mode"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (!kKeys.count(key)) MapError(yaml_path, kv.first.Mark(), "unknown key '" + key + "'");
  }
  for (const char* req : {"image", "resolution", "origin"}) {
    if (!root[req]) MapError(yaml_path, root.Mark(), std::string("missing key '") + req + "'");
  }
  return root;
}

/// occupied_thresh (0.65 if absent), checked with free_thresh and mode.
double MapOccupiedThreshold(const std::filesystem::path& yaml_path, YAML::Node& root) {
  const double occ_th = root["occupied_thresh"]
                            ? MapNumber(yaml_path, root["occupied_thresh"], "occupied_thresh")
                            : 0.65;
  if (occ_th < 0.0 || occ_th > 1.0) {
    MapError(yaml_path, root["occupied_thresh"].Mark(), "occupied_thresh: must be in [0, 1]");
  }
  if (root["free_thresh"]) {
    const double f = MapNumber(yaml_path, root["free_thresh"], "free_thresh");
    if (f < 0.0 || f > occ_th) {
      MapError(yaml_path, root["free_thresh"].Mark(),
               "free_thresh: must be in [0, occupied_thresh]");
    }
  }
  if (root["mode"]) {
    const auto mode = root["mode"].as<std::string>();
    if (mode != "trinary" && mode != "scale" && mode != "raw") {
      MapError(yaml_path, root["mode"].Mark(), "mode: expected trinary, scale or raw");
    }
  }
  return occ_th;
}

/// The map's image (relative to the map file), as an 8-bit image.
cv::Mat ReadMapImage(const std::filesystem::path& yaml_path, YAML::Node& root) {
  std::filesystem::path image = root["image"].as<std::string>();
  if (image.is_relative()) image = yaml_path.parent_path() / image;
  if (!std::filesystem::exists(image)) {
    MapError(yaml_path, root["image"].Mark(), "image: file '" + image.string() + "' is missing");
  }
  cv::Mat img = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
  if (img.empty() || img.depth() != CV_8U) {
    MapError(yaml_path, root["image"].Mark(),
             "image: '" + image.string() + "' is not a readable 8-bit PGM/PNG image");
  }
  return img;
}

/// The grid of an image's occupied pixels (row 0 at the top, as map_server reads it).
OccupancyGrid GridFromImage(const cv::Mat& img, double res, Vec2 origin, bool negate,
                            double occ_th) {
  OccupancyGrid grid(img.cols, img.rows, res, origin);
  const int ch = img.channels();
  const int colour = std::min(ch, 3);
  for (int row = 0; row < img.rows; ++row) {
    const unsigned char* p = img.ptr<unsigned char>(row);
    for (int col = 0; col < img.cols; ++col) {
      // As map_server: the mean of the colour channels; alpha is ignored.
      int sum = 0;
      for (int k = 0; k < colour; ++k) sum += p[col * ch + k];
      const double v = double(sum) / colour;
      const double occ = negate ? v / 255.0 : (255.0 - v) / 255.0;
      if (occ > occ_th) grid.Set(col, img.rows - 1 - row, true);
    }
  }
  return grid;
}

}  // namespace

OccupancyGrid LoadRosMap(const std::filesystem::path& yaml_path) {
  YAML::Node root = LoadMapYaml(yaml_path);
  const double res = MapNumber(yaml_path, root["resolution"], "resolution");
  if (res <= 0.0) MapError(yaml_path, root["resolution"].Mark(), "resolution: must be > 0");
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3) {
    MapError(yaml_path, origin.Mark(), "origin: expected [x, y, yaw]");
  }
  const double ox = MapNumber(yaml_path, origin[0], "origin");
  const double oy = MapNumber(yaml_path, origin[1], "origin");
  const double yaw = MapNumber(yaml_path, origin[2], "origin");
  if (yaw != 0.0) MapError(yaml_path, origin[2].Mark(), "origin: a non-zero yaw is not supported");
  const bool negate = root["negate"] ? MapNumber(yaml_path, root["negate"], "negate") != 0 : false;
  const double occ_th = MapOccupiedThreshold(yaml_path, root);
  const cv::Mat img = ReadMapImage(yaml_path, root);
  return GridFromImage(img, res, {ox, oy}, negate, occ_th);
}

Vec2 EstimateNormalEveryCell(const OccupancyGrid& g, int ix, int iy, Vec2 dir, Vec2 face_normal) {
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int dy = -3; dy <= 3; ++dy) {
    int c = 0, s = 0, s2 = 0;
    for (int dx = -3; dx <= 3; ++dx) {
      if (!g.Occupied(ix + dx, iy + dy)) continue;
      ++c;
      s += dx;
      s2 += dx * dx;
    }
    if (c == 0) continue;
    n += c;
    sx += s;
    sxx += s2;
    sy += c * dy;
    syy += c * dy * dy;
    sxy += dy * s;
  }
  if (n < 3) return face_normal;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
  const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l1 = tr / 2 + disc, l2 = tr / 2 - disc;
  if (l1 < 1.5 * std::max(l2, 1e-12)) return face_normal;
  Vec2 t = std::abs(cxy) > 1e-12 ? Vec2{l1 - cyy, cxy} : (cxx >= cyy ? Vec2{1, 0} : Vec2{0, 1});
  t = t * (1.0 / t.Norm());
  Vec2 normal{-t.y, t.x};
  if (Dot(normal, dir) > 0.0) normal = -normal;
  return normal;
}

std::optional<SurfaceHit> CastCellByCell(const OccupancyGrid& g, Vec2 origin, Vec2 dir,
                                         double max_range_m) {
  const double res = g.resolution_m();
  const double gx = (origin.x - g.origin_m().x) / res, gy = (origin.y - g.origin_m().y) / res;
  double t_enter = 0.0, t_exit = max_range_m / res;
  const double o[2] = {gx, gy}, d[2] = {dir.x, dir.y},
               hi[2] = {double(g.width()), double(g.height())};
  int enter_axis = -1;
  if (!ClipToMap(o, d, hi, t_enter, t_exit, enter_axis)) return std::nullopt;
  const int sx = dir.x > 0 ? 1 : -1, sy = dir.y > 0 ? 1 : -1;
  int ix = std::clamp(static_cast<int>(std::floor(gx + dir.x * t_enter)), 0, g.width() - 1);
  int iy = std::clamp(static_cast<int>(std::floor(gy + dir.y * t_enter)), 0, g.height() - 1);
  const double tdx = dir.x != 0.0 ? std::abs(1.0 / dir.x) : kInf;
  const double tdy = dir.y != 0.0 ? std::abs(1.0 / dir.y) : kInf;
  double tmx = dir.x != 0.0 ? ((sx > 0 ? ix + 1 : ix) - gx) / dir.x : kInf;
  double tmy = dir.y != 0.0 ? ((sy > 0 ? iy + 1 : iy) - gy) / dir.y : kInf;
  Vec2 face =
      enter_axis == 0 ? Vec2{double(-sx), 0.0} : (enter_axis == 1 ? Vec2{0.0, double(-sy)} : -dir);
  double t = t_enter;
  for (;;) {
    if (g.Occupied(ix, iy))
      return SurfaceHit{t * res, EstimateNormalEveryCell(g, ix, iy, dir, face)};
    if (tmx < tmy) {
      t = tmx;
      tmx += tdx;
      ix += sx;
      face = {double(-sx), 0.0};
    } else {
      t = tmy;
      tmy += tdy;
      iy += sy;
      face = {0.0, double(-sy)};
    }
    if (t >= t_exit || ix < 0 || iy < 0 || ix >= g.width() || iy >= g.height()) return std::nullopt;
  }
}

}  // namespace sv
