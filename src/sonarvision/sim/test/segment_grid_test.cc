#include "sonarvision/sim/segment_grid.h"

#include <gtest/gtest.h>

#include "sonarvision/core/rng.h"

namespace sv {
namespace {

std::vector<IndexedSegment> RandomSegments(int n, double size, Rng& rng) {
  std::vector<IndexedSegment> s;
  for (int i = 0; i < n; ++i) {
    const Vec2 a{rng.Uniform(0, size), rng.Uniform(0, size)};
    const Vec2 b = a + UnitFromAngle(rng.Uniform(-kPi, kPi)) * rng.Uniform(0.1, 3.0);
    s.push_back({{a, b}, -1e300});
  }
  return s;
}

TEST(SegmentGrid, CastMatchesBruteForce) {
  Rng rng(11);
  const auto segs = RandomSegments(500, 30.0, rng);
  const SegmentGrid grid(segs);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 o{rng.Uniform(-2, 32), rng.Uniform(-2, 32)};
    const Vec2 d = UnitFromAngle(rng.Uniform(-kPi, kPi));
    double brute = 5.0;
    bool any = false;
    for (const auto& s : segs) {
      const double t = RaySegment(o, d, s.segment);
      if (t >= 0 && t < brute) {
        brute = t;
        any = true;
      }
    }
    const auto hit = grid.Cast(o, d, 5.0, 0.0);
    ASSERT_EQ(any, hit.has_value()) << k;
    if (any) {
      EXPECT_NEAR(hit->distance_m, brute, 1e-9) << k;
      EXPECT_LE(Dot(hit->normal, d), 0.0);
      ++hits;
    }
  }
  EXPECT_GT(hits, 500);
}

TEST(SegmentGrid, SegmentsAppearAtTheirTime) {
  const SegmentGrid grid({{{{2, -1}, {2, 1}}, 5.0}});
  EXPECT_FALSE(grid.Cast({0, 0}, {1, 0}, 5.0, 4.9));
  EXPECT_TRUE(grid.Cast({0, 0}, {1, 0}, 5.0, 5.0));
  const OrientedBox box{{2, 0, 0}, 0.3, 0.3};
  EXPECT_FALSE(grid.Collides(box, 1.0));
  EXPECT_TRUE(grid.Collides(box, 6.0));
}

TEST(SegmentGrid, ClearanceMatchesBruteForce) {
  Rng rng(5);
  const auto segs = RandomSegments(300, 20.0, rng);
  const SegmentGrid grid(segs);
  for (int k = 0; k < 300; ++k) {
    const OrientedBox box{
        {rng.Uniform(0, 20), rng.Uniform(0, 20), rng.Uniform(-3, 3)}, 0.313, 0.2525};
    double brute = 2.0;
    bool collide = false;
    for (const auto& s : segs) {
      brute = std::min(brute, box.DistanceToSegment(s.segment));
      collide |= box.IntersectsSegment(s.segment);
    }
    EXPECT_NEAR(grid.Clearance(box, 2.0, 0.0), brute, 1e-12) << k;
    EXPECT_EQ(grid.Collides(box, 0.0), collide) << k;
  }
}

TEST(SegmentGrid, RayBoxFacesAndMisses) {
  const OrientedBox box{{3, 0, 0}, 0.5, 0.25};
  const auto hit = RayBox({0, 0}, {1, 0}, box, 5.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 2.5, 1e-12);
  EXPECT_NEAR(hit->normal.x, -1.0, 1e-12);
  EXPECT_FALSE(RayBox({0, 1}, {1, 0}, box, 5.0));
  EXPECT_FALSE(RayBox({0, 0}, {1, 0}, box, 2.0));
  EXPECT_FALSE(RayBox({3, 0}, {1, 0}, box, 5.0));  // from inside
}

}  // namespace
}  // namespace sv

namespace sv {
namespace {

TEST(SegmentGrid, ForEachHitReportsEverySegmentInOrderOnce) {
  Rng rng(21);
  const auto segs = RandomSegments(400, 30.0, rng);
  const SegmentGrid grid(segs);
  for (int k = 0; k < 500; ++k) {
    const Vec2 o{rng.Uniform(0, 30), rng.Uniform(0, 30)};
    const Vec2 d = UnitFromAngle(rng.Uniform(-kPi, kPi));
    std::vector<double> brute;
    for (const auto& s : segs) {
      const double t = RaySegment(o, d, s.segment);
      if (t >= 0 && t <= 12.0) brute.push_back(t);
    }
    std::sort(brute.begin(), brute.end());
    std::vector<double> got;
    grid.ForEachHit(o, d, 12.0, 0.0, [&](double t, std::size_t) {
      got.push_back(t);
      return false;
    });
    ASSERT_EQ(got.size(), brute.size()) << k;
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], brute[i], 1e-9);
  }
}

}  // namespace
}  // namespace sv
