#include "sonarvision/sim/point_grid.h"

#include <gtest/gtest.h>

#include "sonarvision/core/rng.h"

namespace sv {
namespace {

// The filter the sonar model applies to every point, in the points' order.
std::vector<Vec2> BruteForceWithin(const std::vector<Vec2>& points, Vec2 center, double reach_m) {
  const double reach2 = reach_m * reach_m;
  std::vector<Vec2> out;
  for (const Vec2& p : points) {
    const Vec2 d = p - center;
    if (Dot(d, d) <= reach2) out.push_back(p);
  }
  return out;
}

// Random points, a share of them on a coarse lattice so that some lie exactly on cell borders
// and exactly at the reach from lattice queries.
std::vector<Vec2> RandomPoints(int n, double size, Rng& rng) {
  std::vector<Vec2> points;
  for (int i = 0; i < n; ++i) {
    if (rng.Bernoulli(0.3)) {
      points.push_back({std::floor(rng.Uniform(0, size)), std::floor(rng.Uniform(0, size))});
    } else {
      points.push_back({rng.Uniform(0, size), rng.Uniform(0, size)});
    }
  }
  return points;
}

TEST(PointGrid, WithinIsTheBruteForceFilterInTheSameOrder) {
  Rng rng(21);
  std::vector<Vec2> got;
  int nonempty = 0;
  for (const double reach_m : {0.0, 0.3, 1.0, 3.0, 7.5}) {
    for (const int n : {0, 1, 50, 3000}) {
      const std::vector<Vec2> points = RandomPoints(n, 40.0, rng);
      const PointGrid grid(points, reach_m);
      EXPECT_GE(grid.cell_m(), reach_m);
      for (int q = 0; q < 300; ++q) {
        // Queries inside, on the lattice, and outside the points' extent.
        const Vec2 c = q % 3 == 0
                           ? Vec2{std::floor(rng.Uniform(-5, 45)), std::floor(rng.Uniform(-5, 45))}
                           : Vec2{rng.Uniform(-10, 50), rng.Uniform(-10, 50)};
        grid.Within(c, &got);
        const std::vector<Vec2> want = BruteForceWithin(points, c, reach_m);
        ASSERT_EQ(got, want) << "reach " << reach_m << " m, " << n << " points, query (" << c.x
                             << ", " << c.y << ")";
        nonempty += !want.empty();
      }
    }
  }
  EXPECT_GT(nonempty, 1000);  // the comparison covered many non-empty answers
}

TEST(PointGrid, KeepsDuplicatesAndTheGivenOrderAcrossCells) {
  // Points given in an order unrelated to their cells, one of them twice.
  const std::vector<Vec2> points{{5, 5}, {1, 1}, {4, 1}, {1, 1}, {2.5, 2.5}, {9, 9}};
  const PointGrid grid(points, 2.5);
  std::vector<Vec2> got;
  grid.Within({2.5, 2.5}, &got);
  EXPECT_EQ(got, (std::vector<Vec2>{{1, 1}, {4, 1}, {1, 1}, {2.5, 2.5}}));
  grid.Within({1e300, -1e300}, &got);  // far away: nothing, no overflow
  EXPECT_TRUE(got.empty());
}

TEST(PointGrid, HugeExtentStaysWithinTheCellLimit) {
  const std::vector<Vec2> points{{0, 0}, {1e7, 3}, {5e6, 1e7}};
  const PointGrid grid(points, 1.0);
  std::vector<Vec2> got;
  grid.Within({1e7, 2.5}, &got);
  EXPECT_EQ(got, (std::vector<Vec2>{{1e7, 3}}));
  EXPECT_LT(grid.MemoryBytes(), 100u * 1000u * 1000u);
}

}  // namespace
}  // namespace sv
