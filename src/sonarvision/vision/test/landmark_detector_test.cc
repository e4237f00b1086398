#include "sonarvision/vision/landmark_detector.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/webcam.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

const LandmarkDetector& Detector() {
  static const LandmarkDetector d{LandmarkDetectorConfig{}};
  return d;
}

cv::Mat Blank() { return cv::Mat(240, 320, CV_8UC3, cv::Scalar(180, 200, 210)); }
const cv::Scalar kBlue(255, 0, 0);

bool SameDetection(const LandmarkDetection& a, const LandmarkDetection& b) {
  if (a.found != b.found || a.circles.size() != b.circles.size() || a.candidates != b.candidates) {
    return false;
  }
  for (std::size_t i = 0; i < a.circles.size(); ++i) {
    if (a.circles[i].center_px != b.circles[i].center_px ||
        a.circles[i].pixels != b.circles[i].pixels) {
      return false;
    }
  }
  return true;
}

TEST(LandmarkDetector, FindsAPairOfCircles) {
  cv::Mat img = Blank();
  cv::circle(img, {140, 90}, 10, kBlue, cv::FILLED);
  cv::circle(img, {170, 90}, 10, kBlue, cv::FILLED);
  const auto d = Detector().Detect(img);
  ASSERT_EQ(d.found, LandmarkFound::kPair);
  EXPECT_NEAR(d.circles[0].center_px.x, 140.5, 0.01);
  EXPECT_NEAR(d.circles[1].center_px.x, 170.5, 0.01);
  EXPECT_NEAR(d.circles[0].center_px.y, 90.5, 0.01);
  EXPECT_TRUE(SameDetection(d, Detector().DetectReference(img)));
}

TEST(LandmarkDetector, ShapeRatioRuleOfEquationOne) {
  for (const auto& [ax, expect] :
       {std::pair{5, LandmarkFound::kNone}, std::pair{8, LandmarkFound::kPair}}) {
    cv::Mat img = Blank();
    // Ellipses 2*ax wide, 20 high: ratio 0.5 is rejected, 0.8 accepted.
    cv::ellipse(img, {140, 90}, {ax, 10}, 0, 0, 360, kBlue, cv::FILLED);
    cv::ellipse(img, {170, 90}, {ax, 10}, 0, 0, 360, kBlue, cv::FILLED);
    const auto d = Detector().Detect(img);
    EXPECT_EQ(d.found, expect) << ax;
    if (!d.circles.empty()) {
      EXPECT_GT(d.circles[0].shape_ratio, 0.7);
    }
  }
}

TEST(LandmarkDetector, PixelCountBounds) {
  cv::Mat small = Blank(), big = Blank();
  cv::circle(small, {140, 90}, 8, kBlue, cv::FILLED);  // ~200 px < 250
  cv::circle(small, {164, 90}, 8, kBlue, cv::FILLED);
  EXPECT_EQ(Detector().Detect(small).found, LandmarkFound::kNone);
  cv::circle(big, {100, 80}, 38, kBlue, cv::FILLED);  // ~4500 px > 4000
  cv::circle(big, {200, 80}, 38, kBlue, cv::FILLED);
  EXPECT_EQ(Detector().Detect(big).found, LandmarkFound::kNone);
}

TEST(LandmarkDetector, OnlyInsideTheBandAroundTheVanishingPoint) {
  cv::Mat high = Blank();
  cv::circle(high, {140, 10}, 9, kBlue, cv::FILLED);  // band is rows 20..150
  cv::circle(high, {170, 10}, 9, kBlue, cv::FILLED);
  EXPECT_EQ(Detector().Detect(high).found, LandmarkFound::kNone);
  cv::Mat edge = Blank();
  cv::circle(edge, {140, 25}, 10, kBlue, cv::FILLED);  // crosses the band's top row
  cv::circle(edge, {170, 25}, 10, kBlue, cv::FILLED);
  const auto d = Detector().Detect(edge);
  EXPECT_EQ(d.found, LandmarkFound::kNone);
  EXPECT_TRUE(SameDetection(d, Detector().DetectReference(edge)));
  LandmarkDetectorConfig cfg;
  cfg.vanishing_row = 60;  // a camera looking down: the band moves up
  EXPECT_EQ(LandmarkDetector(cfg).Detect(edge).found, LandmarkFound::kPair);
}

// Two blue circles of radius 12 px on row 90, centred on columns x0 and x1.
cv::Mat TwoCircles(int x0, int x1) {
  cv::Mat img = Blank();
  for (const int x : {x0, x1}) cv::circle(img, {x, 90}, 12, kBlue, cv::FILLED);
  return img;
}

TEST(LandmarkDetector, ACircleCutByTheFrameEdgeIsNotOne) {
  // The right circle's disc reaches 6 px past the last column: the visible part still passes
  // the shape-ratio and fill rules, but its centroid lies inside the true centre.
  const cv::Mat img = TwoCircles(277, 313);
  const auto d = Detector().Detect(img);
  ASSERT_EQ(d.found, LandmarkFound::kSingle);
  EXPECT_NEAR(d.circles[0].center_px.x, 277.5, 0.01);
  EXPECT_TRUE(SameDetection(d, Detector().DetectReference(img)));
  // The same on the left edge.
  const cv::Mat left = TwoCircles(8, 44);
  EXPECT_EQ(Detector().Detect(left).found, LandmarkFound::kSingle);
  EXPECT_TRUE(SameDetection(Detector().Detect(left), Detector().DetectReference(left)));
  // One pixel clear of the edge (columns 294..318) is inside the frame.
  EXPECT_EQ(Detector().Detect(TwoCircles(270, 306)).found, LandmarkFound::kPair);
}

TEST(LandmarkDetector, RejectsDistractors) {
  cv::Mat img = Blank();
  cv::rectangle(img, {60, 80}, {80, 100}, kBlue, cv::FILLED);   // blue square: fill 1.0
  cv::rectangle(img, {200, 85}, {260, 95}, kBlue, cv::FILLED);  // blue bar
  cv::rectangle(img, {0, 200}, {319, 239}, kBlue, cv::FILLED);  // blue floor
  cv::circle(img, {150, 90}, 9, kBlue, cv::FILLED);             // one circle alone
  const auto d = Detector().Detect(img);
  EXPECT_EQ(d.found, LandmarkFound::kSingle);
  EXPECT_EQ(d.candidates, 1);
  EXPECT_TRUE(SameDetection(d, Detector().DetectReference(img)));
}

TEST(LandmarkDetector, PairNeedsSimilarLevelCircles) {
  cv::Mat uneven = Blank();
  cv::circle(uneven, {140, 90}, 10, kBlue, cv::FILLED);
  cv::circle(uneven, {170, 110}, 10, kBlue, cv::FILLED);  // 20 px lower
  EXPECT_EQ(Detector().Detect(uneven).found, LandmarkFound::kSingle);
  cv::Mat sizes = Blank();
  cv::circle(sizes, {130, 90}, 10, kBlue, cv::FILLED);
  cv::circle(sizes, {175, 90}, 20, kBlue, cv::FILLED);
  EXPECT_EQ(Detector().Detect(sizes).found, LandmarkFound::kSingle);
}

TEST(LandmarkDetector, BadImagesAreInputErrors) {
  EXPECT_THROW_WITH(Detector().Detect(cv::Mat()), InputError, "landmark detector: empty image");
  EXPECT_THROW_WITH(Detector().Detect(cv::Mat(10, 10, CV_8UC1)), InputError,
                    "expected an 8-bit BGR image");
  EXPECT_THROW_WITH(ReadImageBgr("/nonexistent/x.png"), InputError,
                    "/nonexistent/x.png: no such image file");
}

// Rendered frames: the camera and the detector together.

World CorridorWithBox(double box_y) {
  std::string y = WorldYamlFor("builtin:corridor");
  y += "boxes:\n  - {center: [18.6, " + std::to_string(box_y) +
       "], size: [0.3, 0.3], height: 1.6}\n";
  return ParseWorldYaml(y, "t.yaml", ".");
}

cv::Mat Render(const World& w, const Pose2& pose) {
  const CameraRenderer cam(w, CameraConfig{});
  ImageBgr img;
  cam.Render(pose, 0.0, {}, &img);
  return cv::Mat(img.height, img.width, CV_8UC3, img.data.data()).clone();
}

TEST(LandmarkDetector, FindsTheRenderedLandmarkWhereItProjects) {
  const World w = LoadWorld("builtin:corridor");
  const Pose2 pose{16.4, 1.35, 0.0};  // 3.5 m from the end wall
  const auto d = Detector().Detect(Render(w, pose));
  ASSERT_EQ(d.found, LandmarkFound::kPair);
  const CameraRenderer cam(w, CameraConfig{});
  const Landmark& lm = w.landmarks[0];
  const auto left = cam.Project(pose, {lm.LeftCircle().x, lm.LeftCircle().y, lm.height_m});
  const auto right = cam.Project(pose, {lm.RightCircle().x, lm.RightCircle().y, lm.height_m});
  ASSERT_TRUE(left && right);
  EXPECT_NEAR(d.circles[0].center_px.x, left->x, 0.7);
  EXPECT_NEAR(d.circles[0].center_px.y, left->y, 0.7);
  EXPECT_NEAR(d.circles[1].center_px.x, right->x, 0.7);
  LandmarkDetection e = d;
  const CameraConfig cc;
  EstimateLandmarkPose({cc.focal_px(), cc.cx(), cc.cy()}, {}, &e);
  EXPECT_NEAR(e.range_m, 20.0 - 16.5, 0.2);
  EXPECT_NEAR(e.bearing_rad, std::atan2(1.45 - 1.35, 3.5), 0.02);
}

TEST(LandmarkDetector, OcclusionCasesOfFigureSeven) {
  // The landmark's circles sit at y = 1.3 (right, seen from the corridor) and 1.6 (left).
  const Pose2 pose{16.4, 1.45, 0.0};
  // (a) a tall box hides the right circle.
  EXPECT_EQ(Detector().Detect(Render(CorridorWithBox(1.28), pose)).found, LandmarkFound::kSingle);
  // (b) a wide box hides both.
  std::string y = WorldYamlFor("builtin:corridor");
  y += "boxes:\n  - {center: [18.6, 1.45], size: [0.3, 0.9], height: 1.6}\n";
  EXPECT_EQ(Detector().Detect(Render(ParseWorldYaml(y, "t.yaml", "."), pose)).found,
            LandmarkFound::kNone);
  // (c) nothing in the way: both.
  EXPECT_EQ(Detector().Detect(Render(LoadWorld("builtin:corridor"), pose)).found,
            LandmarkFound::kPair);
}

TEST(LandmarkDetector, FastAndReferenceAgreeOnRenderedFrames) {
  std::string y = WorldYamlFor("builtin:corridor");
  y += "distractors:\n"
       "  - {shape: rectangle, at: [14, 2], facing_deg: -90, size: [0.3, 0.3], height: 1.0}\n"
       "  - {shape: circle, at: [12, 0], facing_deg: 90, radius: 0.3, height: 1.0}\n"
       "  - {shape: floor, center: [15, 1], size: [1.0, 0.6]}\n";
  const World w = ParseWorldYaml(y, "t.yaml", ".");
  const CameraRenderer cam(w, CameraConfig{});
  Rng rng(5);
  int pairs = 0;
  for (int k = 0; k < 120; ++k) {
    const Pose2 pose{rng.Uniform(13.5, 18.5), rng.Uniform(0.5, 1.5), rng.Uniform(-0.6, 0.6)};
    ImageBgr img;
    cam.Render(pose, 0.0, {}, &img);
    ImageEffects fx;
    fx.noise_sigma = k % 2 ? 6.0 : 0.0;
    fx.illumination = rng.Uniform(0.6, 1.3);
    cam.ApplyEffects(fx, rng, &img);
    const cv::Mat m(img.height, img.width, CV_8UC3, img.data.data());
    const auto fast = Detector().Detect(m), ref = Detector().DetectReference(m);
    EXPECT_TRUE(SameDetection(fast, ref)) << k;
    pairs += fast.found == LandmarkFound::kPair;
  }
  EXPECT_GT(pairs, 10);
}

}  // namespace
TEST(LandmarkDetector, FindsTheDoorLandmarkThroughTheWebcamAt3m) {
  // builtin:door's landmark (0.15 m circles 1.2 m apart at x = 12) from 3 m, through the
  // webcam model under a light drawn per seed; the navigation detector's settings.
  LandmarkDetectorConfig cfg;
  cfg.min_pixels = 600;
  cfg.max_pixels = 12000;
  cfg.min_spacing_over_radius = 3.0;
  cfg.max_spacing_over_radius = 10.0;
  const LandmarkDetector det(cfg);
  const std::string y =
      "name: door\nsize: [15, 4.6]\nwalls:\n"
      "  - {from: [0, 1], to: [12, 1], color: beige}\n"
      "  - {from: [0, 3.4], to: [12, 3.4], color: beige}\n"
      "  - {from: [12, 1], to: [12, 4.1], color: cream}\n"
      "landmarks:\n"
      "  - {at: [12, 2.6], facing_deg: 180, radius: 0.15, spacing: 1.2, height: 0.7, color: blue}\n"
      "robots:\n  - {name: r0, model: p3at, pose: [1, 2.2, 0]}\n";
  const World w = ParseWorldYaml(y, "door.yaml", ".");
  const CameraConfig cc;
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    CameraRenderer cam(w, cc);
    SceneLight light;
    light.enabled = true;
    light.azimuth = Angle::Radians(rng.Uniform(-kPi, kPi));
    light.elevation = Angle::Degrees(rng.Uniform(35.0, 65.0));
    cam.SetLight(light);
    const Pose2 pose{12.0 - 3.0 - cc.forward_m, 2.6 + rng.Uniform(-0.2, 0.2), 0.0};
    ImageBgr img;
    cam.Render(pose, 0.0, {}, &img);
    WebcamConfig wc;
    wc.enabled = true;
    ApplyWebcam(wc, cc, {0.0}, rng, &img);
    const cv::Mat m(img.height, img.width, CV_8UC3, img.data.data());
    const LandmarkDetection d = det.Detect(m);
    if (d.found != LandmarkFound::kPair) continue;
    ++found;
    const Landmark& lm = w.landmarks[0];
    const auto left = cam.Project(pose, {lm.LeftCircle().x, lm.LeftCircle().y, lm.height_m});
    ASSERT_TRUE(left);
    EXPECT_NEAR(d.circles[0].center_px.x, left->x, 1.5) << "seed " << seed;
    EXPECT_NEAR(d.circles[0].center_px.y, left->y, 1.5) << "seed " << seed;
  }
  EXPECT_EQ(found, 8);
}

}  // namespace sv
