#include "sonarvision/sim/occupancy_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sonarvision/core/rng.h"

namespace sv {
namespace {

TEST(OccupancyGrid, CastHitsAVerticalWall) {
  OccupancyGrid g(200, 100, 0.02, {0, 0});
  for (int y = 0; y < 100; ++y) g.Set(150, y, true);  // wall at x = 3.00 .. 3.02
  const auto hit = g.Cast({0.5, 1.0}, {1, 0}, 5.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 2.5, 1e-9);
  EXPECT_NEAR(hit->normal.x, -1.0, 1e-9);
  EXPECT_NEAR(hit->normal.y, 0.0, 1e-9);
  EXPECT_FALSE(g.Cast({0.5, 1.0}, {-1, 0}, 5.0));
  EXPECT_FALSE(g.Cast({0.5, 1.0}, {1, 0}, 2.4));  // beyond max range
}

TEST(OccupancyGrid, DiagonalWallNormalIsEstimated) {
  OccupancyGrid g(300, 300, 0.02, {0, 0});
  for (int i = 0; i < 300; ++i) g.Set(i, 299 - i, true);  // the line x + y = 6 m
  const auto hit = g.Cast({1.0, 1.0}, {1, 0}, 6.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 4.0, 0.05);
  EXPECT_NEAR(hit->normal.x, -std::sqrt(0.5), 0.05);
  EXPECT_NEAR(hit->normal.y, -std::sqrt(0.5), 0.05);
}

TEST(OccupancyGrid, NormalEqualsAFitOverEveryCell) {
  // Random walls and blobs in a map whose size is no multiple of the blocks: at every occupied
  // cell (the map's edges and the blocks' borders included) the same two doubles.
  OccupancyGrid g(77, 45, 0.02, {0.1, -0.3});
  Rng rng(8);
  for (int k = 0; k < 40; ++k) {
    const int x = int(rng.UniformInt(77)), y = int(rng.UniformInt(45));
    const int w = 1 + int(rng.UniformInt(k % 2 ? 2 : 12)), h = 1 + int(rng.UniformInt(12));
    for (int iy = y; iy < std::min(45, y + h); ++iy) {
      for (int ix = x; ix < std::min(77, x + w); ++ix) g.Set(ix, iy, true);
    }
  }
  for (int i = 0; i < 40; ++i) g.Set(20 + i, 2 + i, true);
  int cells = 0, fitted = 0;
  for (int iy = 0; iy < 45; ++iy) {
    for (int ix = 0; ix < 77; ++ix) {
      if (!g.Occupied(ix, iy)) continue;
      ++cells;
      const Vec2 dir = UnitFromAngle(rng.Uniform(-kPi, kPi)), face{0.0, -1.0};
      const Vec2 a = g.EstimateNormal(ix, iy, dir, face);
      const Vec2 b = EstimateNormalEveryCell(g, ix, iy, dir, face);
      EXPECT_EQ(a.x, b.x) << ix << "," << iy;
      EXPECT_EQ(a.y, b.y) << ix << "," << iy;
      fitted += !(a.x == face.x && a.y == face.y);
    }
  }
  EXPECT_GT(cells, 500);
  EXPECT_GT(fitted, 200);
}

TEST(OccupancyGrid, BlockSkippingMatchesBruteForce) {
  // Random sparse cells: compare against stepping the ray in 1 mm increments.
  OccupancyGrid g(256, 256, 0.02, {-1, -1});
  Rng rng(3);
  for (int k = 0; k < 400; ++k) {
    const int iy =
        int(rng.UniformInt(256));  // one statement each: the same cells with any compiler
    const int ix = int(rng.UniformInt(256));
    g.Set(ix, iy, true);
  }
  for (int k = 0; k < 300; ++k) {
    const Vec2 o{rng.Uniform(-1, 4.1), rng.Uniform(-1, 4.1)};
    const Vec2 d = UnitFromAngle(rng.Uniform(-kPi, kPi));
    const auto hit = g.Cast(o, d, 3.0);
    double brute = -1;
    for (double t = 0; t <= 3.0; t += 0.0005) {
      const Vec2 p = o + d * t;
      const int ix = int(std::floor((p.x + 1) / 0.02)), iy = int(std::floor((p.y + 1) / 0.02));
      if (g.Occupied(ix, iy)) {
        brute = t;
        break;
      }
    }
    // The cast is exact where the 0.5 mm steps can pass over a cell's corner: a hit before the
    // steps' one must be inside an occupied cell just past it.
    if (hit && (brute < 0 || hit->distance_m < brute - 0.001)) {
      const Vec2 p = o + d * (hit->distance_m + 1e-7);
      EXPECT_TRUE(g.Occupied(int(std::floor((p.x + 1) / 0.02)), int(std::floor((p.y + 1) / 0.02))))
          << k;
      continue;
    }
    if (brute < 0) {
      EXPECT_FALSE(hit && hit->distance_m < 2.999) << k;
    } else {
      ASSERT_TRUE(hit) << k;
      EXPECT_NEAR(hit->distance_m, brute, 0.001) << k;
    }
  }
}

TEST(OccupancyGrid, HitsAndNormalsDoNotDependOnTheBlockGrid) {
  // The same cells in a map of 203 x 101 cells and placed 13 cells in inside a larger one (so
  // its 8 x 8 blocks fall elsewhere, and what lies off the small map reads free in both): every
  // ray meets the same cell with the same normal, hits at the small map's edge included.
  OccupancyGrid small(203, 101, 0.02, {0, 0});
  OccupancyGrid big(240, 140, 0.02, {-0.26, -0.26});
  Rng rng(21);
  auto set = [&](int x, int y) {
    small.Set(x, y, true);
    big.Set(x + 13, y + 13, true);
  };
  for (int k = 0; k < 30; ++k) {
    const int x = int(rng.UniformInt(203)), y = int(rng.UniformInt(101));
    const int w = 1 + int(rng.UniformInt(k % 2 ? 3 : 40)), h = 1 + int(rng.UniformInt(40));
    for (int iy = y; iy < std::min(101, y + h); ++iy) {
      for (int ix = x; ix < std::min(203, x + w); ++ix) set(ix, iy);
    }
  }
  for (int y = 0; y < 101; ++y) set(202, y);         // a wall along the small map's last column
  for (int i = 0; i < 80; ++i) set(60 + i, 10 + i);  // and a diagonal one
  int hits = 0, slanted = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 o{rng.Uniform(0.01, 4.05), rng.Uniform(0.01, 2.01)};
    const Vec2 d = UnitFromAngle(rng.Uniform(-kPi, kPi));
    const auto a = small.Cast(o, d, 5.0), b = big.Cast(o, d, 5.0);
    ASSERT_EQ(a.has_value(), b.has_value()) << k;
    if (!a) continue;
    ++hits;
    EXPECT_NEAR(a->distance_m, b->distance_m, 1e-9) << k;
    EXPECT_NEAR(a->normal.x, b->normal.x, 1e-12) << k;
    EXPECT_NEAR(a->normal.y, b->normal.y, 1e-12) << k;
    slanted += std::abs(a->normal.x) > 1e-6 && std::abs(a->normal.y) > 1e-6;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(slanted, 50);  // estimated normals, not only the faces of entry
}

// Cast() against the plain cell-by-cell walk on k rays in g from random points of `area` (lower
// left lo, size): the same hit or miss, the same normal (so the same cell and face), the distance
// within rounding. Every fifth ray runs along an axis (a zero component) from a grid line when
// `on_lines`. Returns the hits.
int ExpectCastsLikeTheCellWalk(const OccupancyGrid& g, Vec2 lo, Vec2 size, int k, bool on_lines,
                               Rng& rng) {
  int hits = 0;
  for (int i = 0; i < k; ++i) {
    Vec2 o{lo.x + rng.Uniform(0, size.x), lo.y + rng.Uniform(0, size.y)};
    Vec2 d = UnitFromAngle(rng.Uniform(-kPi, kPi));
    if (i % 5 == 0) {
      const double s = i % 10 == 0 ? 1.0 : -1.0;
      d = i % 20 < 10 ? Vec2{s, 0.0} : Vec2{0.0, s};
      if (on_lines) {  // on a cell edge: the origin's other coordinate on a grid line
        const double res = g.resolution_m();
        if (d.x == 0.0) o.x = g.origin_m().x + std::round((o.x - g.origin_m().x) / res) * res;
        if (d.y == 0.0) o.y = g.origin_m().y + std::round((o.y - g.origin_m().y) / res) * res;
      }
    }
    const double range = i % 7 == 0 ? rng.Uniform(0.0, 0.5) : 5.0;
    const auto got = g.Cast(o, d, range), want = CastCellByCell(g, o, d, range);
    EXPECT_EQ(got.has_value(), want.has_value()) << "ray " << i;
    if (!got || !want) continue;
    ++hits;
    EXPECT_NEAR(got->distance_m, want->distance_m, 1e-9) << "ray " << i;
    EXPECT_EQ(got->normal.x, want->normal.x) << "ray " << i;
    EXPECT_EQ(got->normal.y, want->normal.y) << "ray " << i;
  }
  return hits;
}

TEST(OccupancyGrid, CastEqualsTheCellByCellWalk) {
  // Random grids whose size is no multiple of the blocks, of walls, boxes and single cells, with
  // rays from inside and outside the map, along cell edges, with zero components, stopping short.
  Rng rng(31);
  for (int m = 0; m < 6; ++m) {
    const int w = 40 + int(rng.UniformInt(300)), h = 30 + int(rng.UniformInt(200));
    // Resolution 0.25 m puts the grid lines on exact doubles (rays along cell edges).
    const double res = m % 2 ? 0.25 : 0.02;
    OccupancyGrid g(w, h, res, {m % 3 ? 0.0 : -0.7, m % 3 ? 0.0 : 0.3});
    for (int k = 0; k < 25; ++k) {
      const int x = int(rng.UniformInt(std::uint64_t(w))),
                y = int(rng.UniformInt(std::uint64_t(h)));
      const int bw = 1 + int(rng.UniformInt(k % 2 ? 3 : 40)), bh = 1 + int(rng.UniformInt(30));
      for (int iy = y; iy < std::min(h, y + bh); ++iy) {
        for (int ix = x; ix < std::min(w, x + bw); ++ix) g.Set(ix, iy, true);
      }
    }
    for (int k = 0; k < 100; ++k) {
      g.Set(int(rng.UniformInt(std::uint64_t(w))), int(rng.UniformInt(std::uint64_t(h))), true);
    }
    for (int y = 0; y < h; ++y) g.Set(w - 1, y, true);  // a wall on the map's last column
    const Vec2 ext = g.extent_m(), lo = g.origin_m() - ext * 0.1;
    const int hits = ExpectCastsLikeTheCellWalk(g, lo, ext * 1.2, 1500, m % 2 == 1, rng);
    EXPECT_GT(hits, 150) << "grid " << m;
  }
}

// Clearance() as a visit of every cell of the search square: the minimum of max(0, distance
// from the box to the cell's centre - half a cell), starting from radius_m.
double ClearanceOfEveryCell(const OccupancyGrid& g, const OrientedBox& box, double radius_m) {
  const double res = g.resolution_m(), r = box.BoundingRadius() + radius_m;
  const Vec2 c = box.pose.position() - g.origin_m();
  const int x0 = std::max(0, int(std::floor((c.x - r) / res)));
  const int x1 = std::min(g.width() - 1, int(std::floor((c.x + r) / res)));
  const int y0 = std::max(0, int(std::floor((c.y - r) / res)));
  const int y1 = std::min(g.height() - 1, int(std::floor((c.y + r) / res)));
  const BoxTester tester(box);
  double best = radius_m;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      if (!g.Occupied(ix, iy)) continue;
      const Vec2 l =
          tester.ToLocal({g.origin_m().x + (ix + 0.5) * res, g.origin_m().y + (iy + 0.5) * res});
      const double dx = std::max(0.0, std::abs(l.x) - box.half_length_m);
      const double dy = std::max(0.0, std::abs(l.y) - box.half_width_m);
      best = std::min(best, std::max(0.0, std::hypot(dx, dy) - res / 2));
    }
  }
  return best;
}

TEST(OccupancyGrid, ClearanceEqualsAVisitOfEveryCell) {
  // Walls, filled boxes and single cells; footprints anywhere (partly off the map too), turned
  // at random, searched out to 0-2.5 m: the nearest-block-first search gives the same double.
  OccupancyGrid g(400, 300, 0.02, {-1, 0.5});
  Rng rng(11);
  for (int k = 0; k < 40; ++k) {
    const int x = int(rng.UniformInt(400)), y = int(rng.UniformInt(300));
    const int w = 1 + int(rng.UniformInt(k < 20 ? 4 : 60)), h = 1 + int(rng.UniformInt(60));
    for (int iy = y; iy < std::min(300, y + h); ++iy) {
      for (int ix = x; ix < std::min(400, x + w); ++ix) g.Set(ix, iy, true);
    }
  }
  for (int k = 0; k < 200; ++k) g.Set(int(rng.UniformInt(400)), int(rng.UniformInt(300)), true);
  int nonzero = 0, below_radius = 0;
  for (int k = 0; k < 3000; ++k) {
    const OrientedBox box{
        {rng.Uniform(-1.5, 7.5), rng.Uniform(0, 7), rng.Uniform(-kPi, kPi)}, 0.313, 0.2525};
    const double radius = k % 10 == 0 ? 2.5 : rng.Uniform(0.0, 1.0);
    const double expected = ClearanceOfEveryCell(g, box, radius);
    ASSERT_EQ(g.Clearance(box, radius), expected) << k;
    nonzero += expected > 0.0;
    below_radius += expected < radius;
  }
  // The cases cover boxes touching cells, boxes near them and boxes with nothing in reach.
  EXPECT_GT(nonzero, 500);
  EXPECT_GT(below_radius, 1000);
  EXPECT_LT(below_radius, 2900);
}

TEST(OccupancyGrid, FootprintCollisionAndClearance) {
  OccupancyGrid g(100, 100, 0.02, {0, 0});
  for (int y = 0; y < 100; ++y) g.Set(50, y, true);  // x in [1.00, 1.02]
  const OrientedBox near{{0.6, 1.0, 0.0}, 0.313, 0.2525};
  EXPECT_FALSE(g.Collides(near));
  EXPECT_NEAR(g.Clearance(near, 1.0), 1.0 - 0.913, 1e-9);
  const OrientedBox touching{{0.7, 1.0, 0.0}, 0.313, 0.2525};
  EXPECT_TRUE(g.Collides(touching));
  EXPECT_LT(g.MemoryBytes(), 100u * 100u);
}

}  // namespace
}  // namespace sv
