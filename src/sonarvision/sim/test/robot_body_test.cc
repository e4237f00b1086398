#include "sonarvision/sim/robot_body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/sim/simulator.h"
#include "sonarvision/sim/test/axis_sonar.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

std::filesystem::path Shipped(const std::string& name) {
  const char* dir = std::getenv("SV_DATA_DIR");
  return std::filesystem::path(dir ? dir : "data") / "robots" / name;
}

World Room(const std::string& walls, const std::string& pose) {
  return ParseWorldYaml("size: [10, 4]\nwalls: [" + walls + "]\nrobots: [{pose: [" + pose + "]}]\n",
                        "t.yaml", ".");
}

TEST(RobotBody, TheDefaultIsThePioneer3AtBodyAndFrontRing) {
  const RobotBody b;
  EXPECT_EQ(b.length_m, kP3atLength_m);
  EXPECT_EQ(b.width_m, kP3atWidth_m);
  EXPECT_EQ(b.center_offset_m, 0.0);
  ASSERT_EQ(b.transducers.size(), 8u);
  EXPECT_EQ(b.transducers[3].position_m.x, Pioneer3AtFrontRing()[3].position_m.x);
  EXPECT_NO_THROW(CheckControllerFrontRing(b.transducers, "p3at"));
}

TEST(RobotBody, AP3dxFileGivesItsBodyPlacedByFrontAndRearAndAllSixteenSonars) {
  const RobotBody b = LoadRobotBody(Shipped("p3dx.p"));
  EXPECT_DOUBLE_EQ(b.length_m, 0.511);
  EXPECT_DOUBLE_EQ(b.width_m, 0.425);
  EXPECT_DOUBLE_EQ(b.center_offset_m, (0.210 - 0.301) / 2);  // the rear is the longer end
  ASSERT_EQ(b.transducers.size(), 16u);
  EXPECT_DOUBLE_EQ(b.transducers[11].position_m.x, -0.255);
  EXPECT_DOUBLE_EQ(b.transducers[11].heading_rad, -170 * kPi / 180);
  EXPECT_NO_THROW(CheckControllerFrontRing(b.transducers, "p3dx.p"));
  const RobotBody pb = LoadRobotBody(Shipped("peoplebot-sh.p"));
  EXPECT_EQ(pb.transducers.size(), 32u);
  EXPECT_EQ(pb.center_offset_m, 0.0);  // RobotLengthFront/Rear 0: half the length each
  EXPECT_DOUBLE_EQ(pb.length_m, 0.513);
}

TEST(RobotBody, AP3dxStopsWithItsOwnFrontRearAndSideAtTheWall) {
  const RobotBody dx = LoadRobotBody(Shipped("p3dx.p"));
  {  // forward into a wall at x = 5: the front is 210 mm ahead of the centre of rotation
    Simulator sim(Room("{from: [5, 0], to: [5, 4]}", "1, 2, 0"), AxisSonarConfig(dx), 1);
    sim.robot(0).Drive({0.6, 0.0});
    for (int i = 0; i < 1500; ++i) sim.Step();
    EXPECT_EQ(sim.truth(0).collisions, 1);
    EXPECT_LE(sim.truth(0).pose.x_m + 0.210, 5.0);
    EXPECT_GT(sim.truth(0).pose.x_m + 0.210, 5.0 - 0.002);
  }
  {  // backward into a wall at x = 1: the rear is 301 mm behind it
    Simulator sim(Room("{from: [1, 0], to: [1, 4]}", "3, 2, 0"), AxisSonarConfig(dx), 1);
    sim.robot(0).Drive({-0.3, 0.0});
    for (int i = 0; i < 1500; ++i) sim.Step();
    EXPECT_EQ(sim.truth(0).collisions, 1);
    EXPECT_GE(sim.truth(0).pose.x_m - 0.301, 1.0);
    EXPECT_LT(sim.truth(0).pose.x_m - 0.301, 1.0 + 0.002);
  }
  {  // the side: a P3-DX (425 mm wide) fits between walls 480 mm apart, a P3-AT (505 mm) not
    const std::string walls = "{from: [0, 1.75], to: [6, 1.75]}, {from: [0, 2.23], to: [6, 2.23]}";
    Simulator at(Room(walls, "8, 2, 0"), AxisSonarConfig(RobotBody{}), 1);
    EXPECT_FALSE(at.Teleport(0, {3, 1.99, 0}));
    Simulator sim(Room(walls, "8, 2, 0"), AxisSonarConfig(dx), 1);
    EXPECT_TRUE(sim.Teleport(0, {3, 1.99, 0}));
    EXPECT_FALSE(sim.Teleport(0, {3, 1.95, 0}));  // 1.95 - 0.2125 < 1.75
    EXPECT_TRUE(sim.Teleport(0, {3, 1.97, 0}));
  }
}

TEST(RobotBody, AP3dxFiresItsSixteenTransducersAtTheFilesPoses) {
  const RobotBody dx = LoadRobotBody(Shipped("p3dx.p"));
  // A closed 10 x 4 m room; the robot at (4, 2) facing 30 deg.
  const std::string walls =
      "{from: [0, 0], to: [10, 0]}, {from: [10, 0], to: [10, 4]}, {from: [10, 4], to: [0, 4]}, "
      "{from: [0, 4], to: [0, 0]}";
  const Pose2 pose{4, 2, 30 * kPi / 180};
  Simulator sim(Room(walls, "4, 2, 30"), AxisSonarConfig(dx), 1);
  ASSERT_EQ(sim.transducers().size(), 16u);
  ASSERT_EQ(sim.robot(0).Transducers().size(), 16u);
  for (int i = 0; i < 70; ++i) sim.Step();  // 0.7 s: 16 firings 40 ms apart
  std::vector<bool> seen(16, false);
  for (const RangeReading& r : sim.robot(0).TakeRanges()) {
    ASSERT_GE(r.transducer, 0);
    ASSERT_LT(r.transducer, 16);
    seen[static_cast<std::size_t>(r.transducer)] = true;
  }
  for (int k = 0; k < 16; ++k) {
    EXPECT_TRUE(seen[static_cast<std::size_t>(k)]) << k;
    // The distance from the .p's transducer pose, along its axis, to the room's walls.
    const TransducerPose& t = dx.transducers[static_cast<std::size_t>(k)];
    const Vec2 at = pose.Transform(t.position_m);
    const double h = pose.heading_rad + t.heading_rad;
    const double dx_ = std::cos(h), dy = std::sin(h);
    double d = 1e9;
    if (dx_ > 1e-12) d = std::min(d, (10 - at.x) / dx_);
    if (dx_ < -1e-12) d = std::min(d, -at.x / dx_);
    if (dy > 1e-12) d = std::min(d, (4 - at.y) / dy);
    if (dy < -1e-12) d = std::min(d, -at.y / dy);
    const auto& m = sim.last_sonar(0, k);
    ASSERT_TRUE(m.has_value()) << k;
    EXPECT_NEAR(m->range_m, std::min(d, 5.0), 1e-6) << "transducer " << k;
  }
}

TEST(RobotBody, AFileTheSimulatorCannotModelIsAOneLineErrorNamingIt) {
  const std::string head = "Subclass x\nRobotLength 500\nRobotWidth 400\n";
  EXPECT_THROW_WITH(RobotBodyFromParams(ParseRobotParams(head, "none.p"), "none.p"), InputError,
                    "none.p: SonarNum: the simulated robot needs at least one SonarUnit");
  RobotParams zero = ParseRobotParams(head + "SonarNum 1\nSonarUnit 0 0 0 0\n", "zero.p");
  zero.width_mm = 0;
  EXPECT_THROW_WITH(RobotBodyFromParams(zero, "zero.p"), InputError,
                    "zero.p: RobotLength and RobotWidth: must be given and > 0");
  EXPECT_THROW_WITH(
      RobotBodyFromParams(ParseRobotParams("Subclass x\nRobotLength 9000\nRobotWidth 400\n"
                                           "SonarNum 1\nSonarUnit 0 0 0 0\n",
                                           "big.p"),
                          "big.p"),
      InputError, "big.p: RobotLength and RobotWidth: the simulator models bodies of at most");
  EXPECT_THROW_WITH(
      RobotBodyFromParams(ParseRobotParams(head + "RobotLengthFront 200\nRobotLengthRear 200\n"
                                                  "SonarNum 1\nSonarUnit 0 0 0 0\n",
                                           "fr.p"),
                          "fr.p"),
      InputError, "fr.p: RobotLengthFront + RobotLengthRear: 200 + 200 mm, not RobotLength (500");
  EXPECT_THROW_WITH(RobotBodyFromParams(ParseRobotParams(head + "SonarNum 2\nSonarUnit 0 0 0 0\n"
                                                                "SonarUnit 1 900 0 0\n",
                                                         "far.p"),
                                        "far.p"),
                    InputError, "far.p: SonarUnit 1: at (900 mm, 0 mm), more than 100 mm outside");
  EXPECT_THROW_WITH(LoadRobotBody("/nonexistent/x.p"), InputError, "/nonexistent/x.p");
}

TEST(RobotBody, TheControllersNeedEightFrontSonarsLeftToRight) {
  const RobotBody b = LoadRobotBody(Shipped("p3dx.p"));
  std::vector<TransducerPose> four(b.transducers.begin(), b.transducers.begin() + 4);
  EXPECT_THROW_WITH(CheckControllerFrontRing(four, "four.p"), InputError,
                    "four.p: the controllers need 8 front sonars (units 0-7, left to right, "
                    "within +-90 deg): the robot has 4");
  std::vector<TransducerPose> rear_first(b.transducers.begin() + 8, b.transducers.end());
  EXPECT_THROW_WITH(CheckControllerFrontRing(rear_first, "rear.p"), InputError,
                    "rear.p: the controllers need 8 front sonars (units 0-7, left to right, "
                    "within +-90 deg): unit 1 faces -130 deg");
  std::vector<TransducerPose> swapped = b.transducers;
  std::swap(swapped[2], swapped[3]);
  EXPECT_THROW_WITH(CheckControllerFrontRing(swapped, "swap.p"), InputError,
                    "unit 3 is not right of unit 2");
}

}  // namespace
}  // namespace sv
