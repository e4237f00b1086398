#include "sonarvision/fusion/processors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

TimePoint At(double s) { return TimePoint(FromSeconds(s)); }

TEST(SonarProcessor, KeepsTheMinimumOfFiveAndDropsStaleTransducers) {
  SonarProcessor b({});
  const double reads[] = {2.0, 5.0, 1.9, 5.0, 2.1, 2.2};  // 5.0: missed echoes
  for (int k = 0; k < 6; ++k) b.Add({3, reads[k], reads[k] < 5.0, At(0.3 * k)});
  RangeFix f = b.Fix(At(1.6));
  EXPECT_TRUE(f.valid[3]);
  EXPECT_DOUBLE_EQ(f.range_m[3], 1.9);  // min of the last five
  EXPECT_FALSE(f.valid[0]);             // never read
  EXPECT_EQ(f.stamp, At(1.5));
  f = b.Fix(At(2.6));  // newest reading 1.1 s old: stale
  EXPECT_FALSE(f.valid[3]);
  b.Add({9, 1.0, true, At(2.6)});  // hostile index: rejected
  EXPECT_EQ(b.rejected(), 1);
}

class VisionProcessorTest : public ::testing::Test {
 protected:
  VisionProcessorTest() : world_(LoadNavWorld("builtin:door")), camera_(world_, CameraConfig{}) {}
  LandmarkFix See(VisionProcessor& a, const Pose2& truth, const Pose2& odo, double t) {
    ImageBgr img;
    camera_.Render(truth, t, {}, &img);
    OdometryReading r;
    r.pose = odo;
    const cv::Mat m(img.height, img.width, CV_8UC3, img.data.data());
    return a.Process(m, r, At(t));
  }
  LandmarkFix SeeNothing(VisionProcessor& a, const Pose2& odo, double t) {
    OdometryReading r;
    r.pose = odo;
    const cv::Mat blank(240, 320, CV_8UC3, cv::Scalar(128, 128, 128));
    return a.Process(blank, r, At(t));
  }
  World world_;
  CameraRenderer camera_;
};

TEST_F(VisionProcessorTest, DetectsTheDoorLandmarkAndItsDepth) {
  VisionProcessor a({});
  // builtin:door: the end wall at x = 12, door centre y = 2.6; camera 0.1 m ahead of centre.
  const Pose2 p{8.9, 2.6, 0.0};
  const LandmarkFix f = See(a, p, p, 0.0);
  ASSERT_EQ(f.source, LandmarkSource::kDetected);
  EXPECT_NEAR(f.depth_m, 3.0, 0.1);
  EXPECT_NEAR(0.5 * (f.left_uv.x + f.right_uv.x), 0.0, 0.01);  // straight ahead
  EXPECT_LT(f.left_uv.x, f.right_uv.x);
  EXPECT_LT(f.left_uv.y, 0.0);  // above the horizon
  // Far away it is too small (the paper: detected 3-4 m before it).
  VisionProcessor far({});
  EXPECT_EQ(See(far, {4.0, 2.6, 0.0}, {4.0, 2.6, 0.0}, 0.0).source, LandmarkSource::kNone);
}

TEST_F(VisionProcessorTest, PredictsWithOdometryUntilTheHoldRunsOut) {
  VisionProcessor a({});
  const Pose2 p{8.9, 2.6, 0.0};
  ASSERT_EQ(See(a, p, p, 0.0).source, LandmarkSource::kDetected);
  // 1 m further and a little to the right, no landmark in the frame: predicted positions
  // match a real detection from there.
  const Pose2 q{9.9, 2.5, 0.05};
  const LandmarkFix pred = SeeNothing(a, q, 1.0);
  ASSERT_EQ(pred.source, LandmarkSource::kPredicted);
  VisionProcessor fresh({});
  const LandmarkFix real = See(fresh, q, q, 1.0);
  ASSERT_EQ(real.source, LandmarkSource::kDetected);
  EXPECT_NEAR(pred.left_uv.x, real.left_uv.x, 0.02);
  EXPECT_NEAR(pred.right_uv.x, real.right_uv.x, 0.02);
  EXPECT_NEAR(pred.left_uv.y, real.left_uv.y, 0.02);
  EXPECT_NEAR(pred.depth_m, real.depth_m, 0.08);
  // After hold_s without a detection the track is gone.
  EXPECT_EQ(SeeNothing(a, q, 1.0 + a.config().hold_s + 0.1).source, LandmarkSource::kNone);
  // Without prediction (the paper's A) a frame without the landmark reports nothing.
  VisionProcessorConfig c;
  c.predict = false;
  VisionProcessor plain(c);
  ASSERT_EQ(See(plain, p, p, 0.0).source, LandmarkSource::kDetected);
  EXPECT_EQ(SeeNothing(plain, q, 0.1).source, LandmarkSource::kNone);
}

// Seen at an angle (heading 0.25 rad to the wall's normal), the two circles are at different
// depths. The track keeps each at its own depth (from their rows), so the prediction from a
// pose square to the wall, 1 m nearer, matches what the camera sees from there.
TEST_F(VisionProcessorTest, PredictionKeepsAWallSeenAtAnAngle) {
  const Pose2 p{9.0, 2.2, 0.25};
  const Pose2 q{10.0, 2.55, 0.0};
  VisionProcessor fresh({});
  const LandmarkFix real = See(fresh, q, q, 1.0);
  ASSERT_EQ(real.source, LandmarkSource::kDetected);
  auto predict = [&] {
    VisionProcessor a({});
    EXPECT_EQ(See(a, p, p, 0.0).source, LandmarkSource::kDetected);
    return SeeNothing(a, q, 1.0);
  };
  // Each circle's depth as the door guard reads a fix.
  auto depths = [](const LandmarkFix& f) { return f.CircleDepthsM(); };
  const auto [real_l, real_r] = depths(real);
  const LandmarkFix pred = predict();
  ASSERT_EQ(pred.source, LandmarkSource::kPredicted);
  EXPECT_NEAR(pred.left_uv.x, real.left_uv.x, 0.01);
  EXPECT_NEAR(pred.right_uv.x, real.right_uv.x, 0.01);
  const auto [pred_l, pred_r] = depths(pred);
  // Within 1 cm (0.2 cm when written).
  EXPECT_NEAR(pred_l, real_l, 0.01);
  EXPECT_NEAR(pred_r, real_r, 0.01);
}

// Seen at an angle to the wall's normal, with the landmark ahead, each circle's depth in the
// detected fix is its true depth in the camera frame within 1.5 cm, from square on to
// 0.5 rad (builtin:door: circles at x = 12, y = 2.6 +- 0.6).
TEST_F(VisionProcessorTest, DepthOfAWallSeenAtAnAngle) {
  for (const double distance_m : {2.4, 3.0}) {
    for (const double heading_rad : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}) {
      SCOPED_TRACE(::testing::Message() << distance_m << " m, " << heading_rad << " rad");
      // The camera `distance_m` from the door's centre, looking at it.
      const Vec2 cam_at = Vec2{12.0, 2.6} - UnitFromAngle(heading_rad) * distance_m;
      const Pose2 cam{cam_at.x, cam_at.y, heading_rad};
      const Vec2 centre = cam_at - UnitFromAngle(heading_rad) * 0.1;
      const Pose2 p{centre.x, centre.y, heading_rad};
      const double true_l = cam.InverseTransform({12.0, 3.2}).x;
      const double true_r = cam.InverseTransform({12.0, 2.0}).x;
      VisionProcessor a({});
      const LandmarkFix f = See(a, p, p, 0.0);
      EXPECT_EQ(f.source, LandmarkSource::kDetected);
      const auto [wall_l, wall_r] = f.CircleDepthsM();
      EXPECT_NEAR(wall_l, true_l, 0.015);
      EXPECT_NEAR(wall_r, true_r, 0.015);
    }
  }
}

// The camera 2.9 m before the door's centre, turning left until the right circle (12, 2.0)
// leaves the 48 deg view: while it is cut by the frame's edge, the pair A detects (if any) has
// each circle at its true depth within 2 cm (a cut circle is not a circle: its centroid would
// lie inward).
TEST_F(VisionProcessorTest, ACircleCutByTheFrameEdgeDoesNotBiasTheDepth) {
  int pairs = 0;
  for (int k = 0; k <= 10; ++k) {
    const double heading_rad = 0.12 + 0.01 * k;
    SCOPED_TRACE(::testing::Message() << heading_rad << " rad");
    const Pose2 cam{9.1, 2.6, heading_rad};
    const Vec2 centre = cam.position() - UnitFromAngle(heading_rad) * 0.1;
    const Pose2 p{centre.x, centre.y, heading_rad};
    const double true_l = cam.InverseTransform({12.0, 3.2}).x;
    const double true_r = cam.InverseTransform({12.0, 2.0}).x;
    VisionProcessor a({});
    const LandmarkFix f = See(a, p, p, 0.0);
    if (f.source != LandmarkSource::kDetected) continue;
    const auto [l, r] = f.CircleDepthsM();
    ++pairs;
    EXPECT_LT(std::max(std::abs(l - true_l), std::abs(r - true_r)), 0.02);
  }
  EXPECT_GE(pairs, 3);  // the pair is seen until its circle reaches the edge
}

// 2-2.4 m from the wall, facing the right circle (12, 2.0), the left one is outside the 48 deg
// view: A reports that lone circle, at its depth from its apparent radius and straight ahead.
// (Nearer than about 1.7 m its top leaves the band of rows the detector searches.)
TEST_F(VisionProcessorTest, ReportsALoneCircleAtItsDepth) {
  for (const double distance_m : {2.0, 2.2, 2.4}) {
    SCOPED_TRACE(::testing::Message() << distance_m << " m");
    VisionProcessor a({});
    const Pose2 p{12.0 - 0.1 - distance_m, 2.0, 0.0};
    const LandmarkFix f = See(a, p, p, 0.0);
    EXPECT_EQ(f.source, LandmarkSource::kNone);
    ASSERT_TRUE(f.single_circle);
    EXPECT_NEAR(f.lone_depth_m, distance_m, 0.05 * distance_m);
    EXPECT_NEAR(f.lone_uv.x, 0.0, 0.01);
    EXPECT_LT(f.lone_uv.y, 0.0);  // above the horizon
  }
  VisionProcessor a({});
  const Pose2 p{8.9, 2.6, 0.0};  // both circles in view: no lone one
  const LandmarkFix f = See(a, p, p, 0.0);
  EXPECT_FALSE(f.single_circle);
  EXPECT_LT(f.lone_depth_m, 0.0);
}

TEST_F(VisionProcessorTest, DropsTheTrackOnceTheLandmarkIsBehind) {
  VisionProcessor a({});
  const Pose2 p{8.9, 2.6, 0.0};
  ASSERT_EQ(See(a, p, p, 0.0).source, LandmarkSource::kDetected);
  EXPECT_EQ(SeeNothing(a, {12.3, 2.6, 0.0}, 1.0).source, LandmarkSource::kNone);
  EXPECT_EQ(a.frames(), 2);
  EXPECT_EQ(a.detections(), 1);
}

}  // namespace
}  // namespace sv
