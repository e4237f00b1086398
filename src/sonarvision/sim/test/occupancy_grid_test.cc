#include "sonarvision/sim/occupancy_grid.h"

#include <gtest/gtest.h>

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

TEST(OccupancyGrid, BlockSkippingMatchesBruteForce) {
  // Random sparse cells: compare against stepping the ray in 1 mm increments.
  OccupancyGrid g(256, 256, 0.02, {-1, -1});
  Rng rng(3);
  for (int k = 0; k < 400; ++k) g.Set(int(rng.UniformInt(256)), int(rng.UniformInt(256)), true);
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
    if (brute < 0) {
      EXPECT_FALSE(hit && hit->distance_m < 2.999) << k;
    } else {
      ASSERT_TRUE(hit) << k;
      EXPECT_NEAR(hit->distance_m, brute, 0.001) << k;
    }
  }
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
