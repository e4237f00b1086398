#include "sonarvision/vision/floor_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/webcam.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

const CameraConfig kCam{};
CameraIntrinsics Intrinsics() { return {kCam.focal_px(), kCam.cx(), kCam.cy()}; }

cv::Mat Render(const World& w, const Pose2& pose, double now_s, double noise_sigma = 0.0) {
  const CameraRenderer cam(w, kCam);
  ImageBgr img;
  cam.Render(pose, now_s, {}, &img);
  if (noise_sigma > 0) {
    ImageEffects fx;
    fx.noise_sigma = noise_sigma;
    Rng rng(3);
    cam.ApplyEffects(fx, rng, &img);
  }
  return cv::Mat(img.height, img.width, CV_8UC3, img.data.data()).clone();
}

// The scan's points in the world frame, for a robot at `pose`.
std::vector<Vec2> WorldPoints(const FloorScan& s, const Pose2& pose) {
  std::vector<Vec2> out;
  for (const Vec2& p : s.points_m) out.push_back(pose.Transform({p.x + kCam.forward_m, p.y}));
  return out;
}

TEST(FloorScan, PlacesTheEndWallsFootAndLeavesTheDoorOpen) {
  // builtin:door: the end wall at x = 12, the 0.75 m door centred at y = 2.6 (2.225-2.975),
  // the room behind it 3 m deep (beyond the scan's 3 m). The camera is 1.9 m from the wall.
  const World w = LoadNavWorld("builtin:door");
  const Pose2 pose{10.0, 2.2, 0.0};
  for (double noise : {0.0, 2.0}) {
    SCOPED_TRACE(noise);
    const FloorScan s = ScanFloor(Render(w, pose, 0.0, noise), {}, Intrinsics(), kCam.height_m);
    EXPECT_NEAR(s.near_depth_m, 0.4 * kCam.focal_px() / 120.0, 1e-9);
    EXPECT_EQ(s.near_columns, 0);
    int right = 0, left = 0;
    double jamb_y = 0.0;  // the right jamb: the right-hand piece's point nearest the opening
    for (const Vec2& p : WorldPoints(s, pose)) {
      EXPECT_NEAR(p.x, 12.0, 0.04);
      EXPECT_FALSE(p.y > 2.225 + 0.01 && p.y < 2.975 - 0.01) << "a foot in the door at " << p.y;
      if (p.y < 2.6) {
        ++right;
        jamb_y = std::max(jamb_y, p.y);
      } else {
        ++left;
      }
    }
    EXPECT_GT(right, 30);
    EXPECT_GT(left, 0);
    // Columns are 4 px apart: 2 cm at 1.9 m.
    EXPECT_NEAR(jamb_y, 2.225, 0.025);
  }
}

// A lit frame through the webcam model, as `nav run --webcam` sees one.
cv::Mat RenderWebcam(const World& w, const Pose2& pose, std::uint64_t seed) {
  CameraRenderer cam(w, kCam);
  cam.SetLight(SceneLight{.enabled = true});
  ImageBgr img;
  cam.Render(pose, 0.0, {}, &img);
  Rng rng(seed);
  ApplyWebcam(WebcamConfig{.enabled = true}, kCam, {0.0}, rng, &img);
  return cv::Mat(img.height, img.width, CV_8UC3, img.data.data()).clone();
}

TEST(FloorScan, LearnsTheFloorThroughTheWebcam) {
  // builtin:door as above, lit and through the webcam, in ten frames of their own exposure,
  // white balance and noise. The fixed colour bounds take the darker, textured floor for
  // obstacles all over; the learned floor places (almost) no foot off the end wall, though the
  // end wall in the shade, as dark as the lit floor and of nearly its hue, mostly reads as
  // floor too. Without the webcam the learned floor finds the end wall as the bounds do.
  const World w = LoadNavWorld("builtin:door");
  const Pose2 pose{10.0, 2.2, 0.0};
  FloorScanConfig learned;
  learned.learn_floor = true;
  auto stray = [&](const FloorScan& s) {
    int n = 0;
    for (const Vec2& p : WorldPoints(s, pose)) {
      const bool in_door = p.y > 2.225 + 0.01 && p.y < 2.975 - 0.01;
      n += std::abs(p.x - 12.0) < 0.1 && !in_door ? 0 : 1;
    }
    return n;
  };
  int learned_stray = 0, fixed_stray = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const cv::Mat m = RenderWebcam(w, pose, seed);
    learned_stray += stray(ScanFloor(m, learned, Intrinsics(), kCam.height_m));
    fixed_stray += stray(ScanFloor(m, {}, Intrinsics(), kCam.height_m));
  }
  EXPECT_LE(learned_stray, 10);
  EXPECT_GT(fixed_stray, 10 * 10);
  const FloorScan clean = ScanFloor(Render(w, pose, 0.0, 2.0), learned, Intrinsics(), 0.4);
  EXPECT_EQ(stray(clean), 0);
  EXPECT_GT(clean.points_m.size(), 30u);
}

TEST(FloorScan, FindsAPillarsFootAndTheSideWalls) {
  const NavLayout l = MakeNavLayout(NavWorldKind::kObstacle, 0);
  const World w = LoadNavWorld("builtin:door-obstacle");
  const Pose2 pose{l.obstacle_center.x - 2.0, l.obstacle_center.y, 0.0};
  const FloorScan s =
      ScanFloor(Render(w, pose, l.obstacle_appear_s + 1.0), {}, Intrinsics(), kCam.height_m);
  int pillar = 0;
  const double y0 = l.y0_m, y1 = l.y0_m + l.width_m;
  for (const Vec2& p : WorldPoints(s, pose)) {
    const bool on_pillar = (p - l.obstacle_center).Norm() <= 0.3;
    const bool on_wall = std::abs(p.y - y0) < 0.08 || std::abs(p.y - y1) < 0.08;
    EXPECT_TRUE(on_pillar || on_wall) << p.x << ", " << p.y;
    pillar += on_pillar;
  }
  // 0.4 m at 2 m: about 70 px, some 17 columns.
  EXPECT_GE(pillar, 12);
  // Before it appears, only the walls.
  const FloorScan before = ScanFloor(Render(w, pose, 0.0), {}, Intrinsics(), kCam.height_m);
  for (const Vec2& p : WorldPoints(before, pose)) EXPECT_GT((p - l.obstacle_center).Norm(), 0.3);
}

// A synthetic frame: floor from row `foot_row` down, a wall colour above.
cv::Mat Split(int foot_row) {
  cv::Mat m(240, 320, CV_8UC3, cv::Scalar(170, 206, 222));
  m.rowRange(foot_row, 240).setTo(cv::Scalar(100, 110, 116));
  return m;
}

TEST(FloorScan, DepthFromTheFootsRow) {
  const FloorScanConfig cfg;
  const double fh = kCam.focal_px() * 0.4;
  const FloorScan s = ScanFloor(Split(180), cfg, Intrinsics(), 0.4);
  ASSERT_EQ(s.points_m.size(), 80u);  // every 4th column
  for (const Vec2& p : s.points_m) EXPECT_NEAR(p.x, fh / (180.0 - 120.0), 1e-9);
  // Left to right: y from positive to negative, on the columns' rays.
  EXPECT_NEAR(s.points_m.front().y, -(2.5 - 160.0) * s.points_m.front().x / kCam.focal_px(), 1e-9);
  EXPECT_GT(s.points_m.front().y, 0.0);
  EXPECT_LT(s.points_m.back().y, 0.0);
  // Beyond max_range_m: nothing.
  FloorScanConfig near = cfg;
  near.max_range_m = 2.0;  // the foot is at 2.4 m
  EXPECT_TRUE(ScanFloor(Split(180), near, Intrinsics(), 0.4).points_m.empty());
}

TEST(FloorScan, AllFloorAllWallAndSpecks) {
  const FloorScanConfig cfg;
  const FloorScan wall = ScanFloor(Split(240), cfg, Intrinsics(), 0.4);
  EXPECT_TRUE(wall.points_m.empty());
  EXPECT_EQ(wall.near_columns, 80);
  cv::Mat floor = Split(0);
  const FloorScan open = ScanFloor(floor, cfg, Intrinsics(), 0.4);
  EXPECT_TRUE(open.points_m.empty());
  EXPECT_EQ(open.near_columns, 0);
  // Two non-floor pixels in a column are noise, three are a foot.
  floor.at<cv::Vec3b>(200, 2) = floor.at<cv::Vec3b>(199, 2) = cv::Vec3b(0, 0, 255);
  EXPECT_TRUE(ScanFloor(floor, cfg, Intrinsics(), 0.4).points_m.empty());
  floor.at<cv::Vec3b>(198, 2) = cv::Vec3b(0, 0, 255);
  const FloorScan speck = ScanFloor(floor, cfg, Intrinsics(), 0.4);
  ASSERT_EQ(speck.points_m.size(), 1u);
  EXPECT_NEAR(speck.points_m[0].x, kCam.focal_px() * 0.4 / (201.0 - 120.0), 1e-9);
}

TEST(FloorScan, FastAndReferenceAgree) {
  auto same = [](const FloorScan& a, const FloorScan& b) {
    ASSERT_EQ(a.points_m.size(), b.points_m.size());
    for (std::size_t i = 0; i < a.points_m.size(); ++i) {
      EXPECT_EQ(a.points_m[i].x, b.points_m[i].x);
      EXPECT_EQ(a.points_m[i].y, b.points_m[i].y);
    }
    EXPECT_EQ(a.near_columns, b.near_columns);
    EXPECT_EQ(a.near_depth_m, b.near_depth_m);
  };
  const NavLayout l = MakeNavLayout(NavWorldKind::kObstacle, 0);
  const World w = LoadNavWorld("builtin:door-obstacle");
  Rng rng(11);
  int points = 0;
  for (int k = 0; k < 40; ++k) {
    const Pose2 pose{rng.Uniform(2.0, 11.5), rng.Uniform(1.3, 3.1), rng.Uniform(-0.8, 0.8)};
    const cv::Mat m = Render(w, pose, l.obstacle_appear_s + 1.0, k % 2 ? 6.0 : 0.0);
    FloorScanConfig cfg;
    cfg.column_step_px = 1 + k % 5;
    cfg.tolerance = k % 3 == 0 ? 20 : 8;
    cfg.learn_floor = k % 4 == 1;
    cfg.chroma_tolerance = k % 8 == 1 ? 0.01 : 0.03;
    const FloorScan fast = ScanFloor(m, cfg, Intrinsics(), kCam.height_m);
    points += static_cast<int>(fast.points_m.size());
    same(fast, ScanFloorReference(m, cfg, Intrinsics(), kCam.height_m));
  }
  EXPECT_GT(points, 1000);
  // Pure noise, where the bounds' rounding decides many pixels.
  cv::Mat noise(240, 320, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(70), cv::Scalar::all(140));
  same(ScanFloor(noise, {}, Intrinsics(), 0.4), ScanFloorReference(noise, {}, Intrinsics(), 0.4));
}

TEST(FloorScan, RejectsBadInputWithTheFieldsName) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const cv::Mat ok = Split(200);
  EXPECT_NE(message([&] { ScanFloor(cv::Mat(), {}, Intrinsics(), 0.4); }).find("BGR"),
            std::string::npos);
  EXPECT_NE(
      message([&] { ScanFloor(cv::Mat(10, 10, CV_8UC1), {}, Intrinsics(), 0.4); }).find("BGR"),
      std::string::npos);
  EXPECT_NE(message([&] { ScanFloor(ok, {}, Intrinsics(), 0.0); }).find("camera_height_m"),
            std::string::npos);
  FloorScanConfig bad;
  bad.min_gain = 1.2;
  EXPECT_NE(message([&] { ScanFloor(ok, bad, Intrinsics(), 0.4); }).find("floor_scan.min_gain"),
            std::string::npos);
  bad = {};
  bad.floor_bgr[1] = 300;
  EXPECT_NE(message([&] { bad.Validate(); }).find("floor_scan.floor_bgr"), std::string::npos);
  bad = {};
  bad.column_step_px = 0;
  EXPECT_NE(message([&] { bad.Validate(); }).find("floor_scan.column_step_px"), std::string::npos);
  bad = {};
  bad.learn_rows_px = 0;
  EXPECT_NE(message([&] { bad.Validate(); }).find("floor_scan.learn_rows_px"), std::string::npos);
  bad = {};
  bad.min_brightness = 1.5;
  EXPECT_NE(message([&] { bad.Validate(); }).find("floor_scan.min_brightness"), std::string::npos);
  bad = {};
  bad.chroma_tolerance = std::nan("");
  EXPECT_NE(message([&] { bad.Validate(); }).find("floor_scan.chroma_tolerance"),
            std::string::npos);
}

}  // namespace
}  // namespace sv
