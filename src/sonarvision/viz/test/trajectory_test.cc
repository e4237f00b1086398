#include "sonarvision/viz/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/sonar/ring.h"

namespace sv {
namespace {

TEST(Trajectory, DrawsWallsLandmarkAndPath) {
  const World w = LoadWorld("builtin:corridor");
  RunResult run;
  run.robots.resize(1);
  for (int i = 0; i <= 50; ++i) {
    TraceSample s;
    s.t_s = i * 0.1;
    s.pose = {1.0 + 0.1 * i, 1.0, 0.0};
    s.ranges_m.assign(8, 0.8);
    s.echoes.assign(8, true);
    run.robots[0].trace.push_back(s);
  }
  const auto dir = std::filesystem::temp_directory_path() / "sv_traj_test";
  std::filesystem::create_directories(dir);
  TrajectoryPictureOptions o;
  o.max_side_px = 1030;  // 1000 px for 20 m: 50 px per metre, 30 px margins
  WriteTrajectoryPictures(w, run, Pioneer3AtFrontRing(), o, dir / "t.png", dir / "t.svg");
  const cv::Mat img = cv::imread((dir / "t.png").string());
  ASSERT_FALSE(img.empty());
  const double ppm = (1030 - 60) / 20.0;
  EXPECT_EQ(img.cols, static_cast<int>(std::ceil(20 * ppm + 60)));
  auto px = [&](double x, double y) {
    const int c = static_cast<int>(30 + x * ppm), r = static_cast<int>(img.rows - 30 - y * ppm);
    return img.at<cv::Vec3b>(r, c);
  };
  const cv::Vec3b wall = px(5.0, 0.0);
  EXPECT_LT(wall[0] + wall[1] + wall[2], 150);  // dark wall line
  const Landmark& lm = w.landmarks[0];
  const Vec2 c = lm.LeftCircle() + lm.facing * lm.radius_m;
  const cv::Vec3b blue = px(c.x, c.y);
  EXPECT_GT(blue[0], 200);  // BGR: blue channel high
  EXPECT_LT(blue[2], 60);
  const cv::Vec3b empty = px(5.0, 4.0);  // outside the corridor, far from everything
  EXPECT_EQ(empty, cv::Vec3b(255, 255, 255));
  // A marked point there is drawn teal; a NaN one is skipped.
  o.marks_m = {{5.0, 4.0}, {std::nan(""), 1.0}};
  WriteTrajectoryPictures(w, run, Pioneer3AtFrontRing(), o, dir / "m.png", {});
  const cv::Mat marked = cv::imread((dir / "m.png").string());
  ASSERT_FALSE(marked.empty());
  const int mc = static_cast<int>(30 + 5.0 * ppm),
            mr = static_cast<int>(marked.rows - 30 - 4.0 * ppm);
  const cv::Vec3b teal = marked.at<cv::Vec3b>(mr, mc);
  EXPECT_GT(teal[0], teal[2] + 80);  // BGR: blue and green over red
  EXPECT_GT(teal[1], teal[2] + 80);
  std::ifstream svg(dir / "t.svg");
  std::stringstream ss;
  ss << svg.rdbuf();
  EXPECT_NE(ss.str().find("<svg"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Trajectory, UnwritablePathIsAnInputError) {
  const World w = LoadWorld("builtin:corridor-plain");
  EXPECT_THROW_WITH(
      WriteTrajectoryPictures(w, {}, Pioneer3AtFrontRing(), {}, "/nonexistent_sv/t.png", ""),
      InputError, "/nonexistent_sv/t.png: cannot write PNG");
}

}  // namespace
}  // namespace sv
