#include "sonarvision/sim/nxt_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/shapes/shape_worlds.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

// A 3 m arena with one object of `shape` at (1.5, 1.5), 0.16 m across, 0.18 m tall.
World OneObject(const std::string& shape, double heading_deg = 0) {
  return ParseWorldYaml(OneObjectArenaYaml(shape, heading_deg), "test.yaml", ".");
}

NxtSimConfig Ideal() {
  NxtSimConfig c;
  c.ultrasonic.noise_sigma_m = 0;
  c.ultrasonic.dropout_prob = 0;
  c.servo.frac_sigma = 0;
  c.servo.abs_sigma = Angle::Degrees(0);
  c.odometry_frac_sigma = 0;
  return c;
}

TEST(NxtSim, UltrasonicReadsTheBoxFaceInCentimetres) {
  // Robot centre at x = 1.0: the sensor (9 cm ahead) is 0.5 - 0.08 - 0.09 = 0.33 m from the face.
  NxtSim nxt(OneObject("box"), {1.0, 1.5, 0.0}, Ideal(), 1);
  const UltrasonicReading r = nxt.Ping();
  EXPECT_TRUE(r.echo);
  EXPECT_NEAR(r.range_cm, 33, 1);
  EXPECT_GT(ToSeconds(nxt.Now()), 0.0);  // a ping takes time
}

TEST(NxtSim, NoEchoReadsTwoFiftyFive) {
  // Pointing up and over the low walls: nothing within 2.55 m echoes.
  NxtSim nxt(OneObject("box"), {0.5, 0.5, kPi / 4}, Ideal(), 1);
  nxt.MoveMount(Angle::Degrees(0), Angle::Degrees(60));
  const UltrasonicReading r = nxt.Ping();
  EXPECT_FALSE(r.echo);
  EXPECT_EQ(r.range_cm, 255);
}

TEST(NxtSim, SlopedPyramidFacesEchoOnlyNearTheirNormal) {
  // The pyramid's faces rise at atan(0.18 / 0.08) = 66 deg: their normals point 24 deg above
  // the horizon, toward the sensor. Tilted down 24 deg the beam meets the face head on; tilted
  // up 24 deg every ray of the +-15 deg cone meets it at 33 deg or more, beyond the 25 deg
  // critical angle, and the beam passes over the low walls: no echo (faces only here).
  NxtSimConfig c = Ideal();
  c.ultrasonic.edge_echo_prob = 0;
  NxtSim nxt(OneObject("pyramid"), {1.1, 1.5, 0.0}, c, 1);
  nxt.MoveMount(Angle::Degrees(0), Angle::Degrees(-24));
  const UltrasonicReading down = nxt.Ping();
  EXPECT_TRUE(down.echo);
  EXPECT_NEAR(down.range_cm, 25, 2);  // 0.27 / (cos 24 + 0.444 sin 24) = 0.247 m
  nxt.MoveMount(Angle::Degrees(0), Angle::Degrees(48));
  EXPECT_FALSE(nxt.Ping().echo);
  nxt.MoveMount(Angle::Degrees(0), Angle::Degrees(-120));  // clamped at the mount's -50 deg
  EXPECT_NEAR(nxt.Mount().tilt.degrees(), -50.0, 1e-9);
}

TEST(NxtSim, ABoxCornerEchoesThroughItsEdge) {
  // Approached corner first (box turned 45 deg), both faces meet the beam at 45 deg: silent
  // but for the vertical edge nearest the sensor.
  NxtSimConfig c = Ideal();
  c.ultrasonic.edge_echo_prob = 0;
  NxtSim faces(OneObject("box", 45), {1.0, 1.5, 0.0}, c, 1);
  EXPECT_FALSE(faces.Ping().echo);
  c.ultrasonic.edge_echo_prob = 1;
  NxtSim edges(OneObject("box", 45), {1.0, 1.5, 0.0}, c, 1);
  const UltrasonicReading r = edges.Ping();
  EXPECT_TRUE(r.echo);
  // The corner is 0.08 * sqrt(2) = 0.113 m before the centre: 1.5 - 0.113 - 1.09 = 0.297 m.
  EXPECT_NEAR(r.range_cm, 30, 1);
}

TEST(NxtSim, CastMeetsTheSolidsOwnFaces) {
  const NxtSim nxt(OneObject("pyramid"), {1.0, 1.5, 0.0}, Ideal(), 1);
  // Level at 9 cm: the pyramid's x face at height z is at x = 1.5 - 0.08 (1 - z / 0.18).
  const auto h = nxt.Cast({1.0, 1.5, 0.09}, {1, 0, 0}, 2.0);
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->object, 0);
  EXPECT_NEAR(h->distance_m, 0.5 - 0.08 * 0.5, 1e-9);
  EXPECT_NEAR(std::atan2(h->normal.z, -h->normal.x), std::atan2(0.08, 0.18), 1e-9);
  // Above the apex it passes over and meets the far wall.
  const auto over = nxt.Cast({1.0, 1.5, 0.20}, {1, 0, 0}, 3.0);
  ASSERT_TRUE(over.has_value());
  EXPECT_EQ(over->object, -1);
  EXPECT_NEAR(over->distance_m, 2.0, 1e-9);
}

TEST(NxtSim, ServoErrorsAccumulateOverMoves) {
  NxtSimConfig c = Ideal();
  c.servo.frac_sigma = 0.03;
  c.servo.abs_sigma = Angle::Degrees(0.3);
  // After n moves of 10 deg out and back, the error's spread grows like sqrt(2n).
  double sum2_few = 0, sum2_many = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    NxtSim nxt(OneObject("box"), {0.5, 0.5, 0.0}, c, 100 + t);
    for (int i = 0; i < 40; ++i) {
      nxt.MoveMount(Angle::Degrees(i % 2 ? -10 : 10), Angle::Degrees(0));
      if (i == 3)
        sum2_few += std::pow(nxt.true_mount().pan.degrees() - nxt.Mount().pan.degrees(), 2);
    }
    sum2_many += std::pow(nxt.true_mount().pan.degrees() - nxt.Mount().pan.degrees(), 2);
  }
  const double sd_few = std::sqrt(sum2_few / trials), sd_many = std::sqrt(sum2_many / trials);
  // Per move: sqrt(0.3^2 + (0.03 * 10)^2) = 0.42 deg.
  EXPECT_NEAR(sd_few, 0.42 * 2, 0.2);
  EXPECT_NEAR(sd_many, 0.42 * std::sqrt(40.0), 0.6);
}

TEST(NxtSim, DrivingIntoAnObjectStopsAndCounts) {
  NxtSim nxt(OneObject("box"), {1.0, 1.5, 0.0}, Ideal(), 1);
  nxt.Drive({0.2, 0.0});
  nxt.Wait(std::chrono::seconds(5));
  EXPECT_EQ(nxt.collisions(), 1);
  EXPECT_LT(nxt.pose().x_m, 1.5 - 0.08 - 0.1 + 1e-9);
  EXPECT_GT(nxt.pose().x_m, 1.5 - 0.08 - 0.1 - 0.01);
  EXPECT_THROW_WITH(NxtSim(OneObject("box"), {1.5, 1.5, 0.0}, Ideal(), 1), InputError,
                    "nxt: the start pose overlaps a wall or an object");
}

TEST(NxtSim, TheWebcamSeesTheObjectAhead) {
  NxtSim nxt(OneObject("pyramid", 20), {1.1, 1.5, 0.0}, Ideal(), 1);
  const CameraFrame f = nxt.Grab();
  const cv::Mat img(f.image.height, f.image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(f.image.data.data()));
  if (const char* dump = std::getenv("SV_DUMP_FRAME")) cv::imwrite(dump, img);
  // Dark object pixels at the centre, the light floor at the bottom corners.
  const cv::Vec3b mid = img.at<cv::Vec3b>(150, 160), corner = img.at<cv::Vec3b>(235, 5);
  EXPECT_LT(mid[0] + mid[1] + mid[2], 300);
  EXPECT_GT(corner[0] + corner[1] + corner[2], 500);
}

TEST(NxtSim, ArenasAreReproducibleAndValid) {
  RegisterShapeWorlds();  // "shapes:SEED" below
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const ShapeArena a = MakeShapeArena(seed), b = MakeShapeArena(seed);
    EXPECT_EQ(ShapeArenaYaml(a), ShapeArenaYaml(b));
    ASSERT_GE(a.objects.size(), 3u);
    int tri = 0;
    for (const auto& o : a.objects) tri += o.shape == ShapeClass::kTriangle;
    EXPECT_GE(tri, 1);
    EXPECT_LT(tri, static_cast<int>(a.objects.size()));
    const World w = LoadWorld("shapes:" + std::to_string(seed));
    EXPECT_EQ(w.boxes.size(), a.objects.size());
    EXPECT_NO_THROW(NxtSim(w, a.start, NxtSimConfig{}, seed));
  }
}

}  // namespace
}  // namespace sv
