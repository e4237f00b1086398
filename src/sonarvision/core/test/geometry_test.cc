#include "sonarvision/core/geometry.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "sonarvision/core/rng.h"

namespace sv {
namespace {

TEST(Geometry, WrapAngleRange) {
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(WrapAngle(-0.5 - 4 * kPi), -0.5, 1e-12);
}

TEST(Geometry, WrapAngleIsTheFmodFormulaBitForBit) {
  // The wrap by fmod written out, on angles near and far from the range, the boundaries of its
  // fast path, and the values that are not numbers.
  auto by_fmod = [](double a) {
    a = std::fmod(a + kPi, 2.0 * kPi);
    if (a <= 0.0) a += 2.0 * kPi;
    return a - kPi;
  };
  std::vector<double> angles = {0.0,
                                -0.0,
                                kPi,
                                -kPi,
                                3 * kPi,
                                -3 * kPi,
                                kPi - 1e-16,
                                -kPi + 1e-16,
                                2 * kPi - kPi,
                                -2 * kPi - kPi,
                                std::nextafter(kPi, 10.0),
                                std::nextafter(-3 * kPi, 0.0),
                                std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN()};
  Rng rng(7);
  for (int i = 0; i < 200000; ++i) angles.push_back(rng.Uniform(-20.0, 20.0));
  for (int i = 0; i < 1000; ++i) angles.push_back(std::nextafter(kPi, rng.Uniform(0.0, 7.0)));
  for (double a : angles) {
    const double want = by_fmod(a), got = WrapAngle(a);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(want)) << a;
  }
}

TEST(Geometry, AngleUnits) {
  EXPECT_NEAR(Angle::Degrees(90).radians(), kPi / 2, 1e-15);
  EXPECT_NEAR(Angle::Radians(kPi).degrees(), 180.0, 1e-12);
}

TEST(Geometry, PoseTransformRoundTrip) {
  const Pose2 p{1.0, 2.0, 0.7};
  const Vec2 local{0.3, -0.4};
  const Vec2 back = p.InverseTransform(p.Transform(local));
  EXPECT_NEAR(back.x, local.x, 1e-12);
  EXPECT_NEAR(back.y, local.y, 1e-12);
  const Vec2 fwd = Pose2{0, 0, kPi / 2}.Transform({1, 0});
  EXPECT_NEAR(fwd.x, 0.0, 1e-12);
  EXPECT_NEAR(fwd.y, 1.0, 1e-12);
}

TEST(Geometry, RaySegmentHitsAndMisses) {
  const Segment wall{{2, -1}, {2, 1}};
  EXPECT_NEAR(RaySegment({0, 0}, {1, 0}, wall), 2.0, 1e-12);
  EXPECT_LT(RaySegment({0, 0}, {-1, 0}, wall), 0.0);  // behind
  EXPECT_LT(RaySegment({0, 0}, {0, 1}, wall), 0.0);   // parallel
  EXPECT_LT(RaySegment({0, 5}, {1, 0}, wall), 0.0);   // beyond the end
}

TEST(Geometry, SegmentIntersection) {
  EXPECT_TRUE(SegmentsIntersect({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}));
  EXPECT_FALSE(SegmentsIntersect({{0, 0}, {1, 0}}, {{0, 1}, {1, 1}}));
  EXPECT_TRUE(SegmentsIntersect({{0, 0}, {1, 0}}, {{1, 0}, {1, 1}}));  // touching
  EXPECT_NEAR(DistanceSegmentSegment({{0, 0}, {1, 0}}, {{0, 1}, {1, 1}}), 1.0, 1e-12);
}

TEST(Geometry, OrientedBoxSegment) {
  const OrientedBox box{{0, 0, kPi / 4}, 0.5, 0.25};
  EXPECT_TRUE(box.Contains({0.3, 0.3}));
  EXPECT_FALSE(box.Contains({0.3, -0.3}));
  EXPECT_TRUE(box.IntersectsSegment({{-1, 0}, {1, 0}}));
  EXPECT_FALSE(box.IntersectsSegment({{-1, 1}, {1, 1}}));
  // A segment fully inside counts as intersecting.
  EXPECT_TRUE(box.IntersectsSegment({{0.0, 0.0}, {0.1, 0.1}}));
  const OrientedBox axis{{0, 0, 0}, 0.5, 0.25};
  EXPECT_NEAR(axis.DistanceToSegment({{-1, 1}, {1, 1}}), 0.75, 1e-12);
}

TEST(Geometry, OrientedBoxOverlap) {
  const OrientedBox a{{0, 0, 0}, 0.3, 0.25};
  EXPECT_TRUE(a.Intersects({{0.5, 0, 0.3}, 0.3, 0.25}));
  EXPECT_FALSE(a.Intersects({{1.0, 0, 0}, 0.3, 0.25}));
  // Rotated by 45 degrees its corner reaches x = 0.7 - 0.424 < 0.3; unrotated it stops at 0.4.
  EXPECT_TRUE(a.Intersects({{0.7, 0, kPi / 4}, 0.3, 0.3}));
  EXPECT_FALSE(a.Intersects({{0.7, 0, 0}, 0.3, 0.3}));
  EXPECT_FALSE(a.Intersects({{0.7, 0.8, kPi / 4}, 0.3, 0.3}));
}

}  // namespace
}  // namespace sv
