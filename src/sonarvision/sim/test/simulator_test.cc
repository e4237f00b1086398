#include "sonarvision/sim/simulator.h"

#include <gtest/gtest.h>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

World Parse(const std::string& yaml) { return ParseWorldYaml(yaml, "t.yaml", "."); }

SimConfig Quiet() {
  SimConfig c;
  c.sonar.dropout_prob = 0;
  c.sonar.noise_sigma_m = 0;
  c.sonar.false_echo_rate_per_m = 0;
  return c;
}

const char* kWallAhead =
    "size: [10, 4]\nwalls: [{from: [5, 0], to: [5, 4]}]\nrobots: [{pose: [1, 2, 0]}]\n";

TEST(Simulator, StopsAtAWallAndCountsOneCollision) {
  Simulator sim(Parse(kWallAhead), Quiet(), 1);
  sim.robot(0).Drive({0.6, 0.0});
  for (int i = 0; i < 2000; ++i) sim.Step();  // 20 s: would travel 11 m
  const RobotTruth& t = sim.truth(0);
  EXPECT_EQ(t.collisions, 1);
  EXPECT_TRUE(t.stalled);
  EXPECT_LE(t.pose.x_m + 0.313, 5.0);
  EXPECT_GT(t.pose.x_m + 0.313, 5.0 - 0.002);  // stopped within 2 mm of the wall
  EXPECT_LT(t.min_clearance_m, 0.002);
  EXPECT_TRUE(sim.robot(0).Odometry().stalled);
}

TEST(Simulator, NeverTunnelsThroughAThinWallAtSpeed) {
  SimConfig c = Quiet();
  c.step = std::chrono::milliseconds(500);  // coarse steps
  c.limits.max_forward_mps = 50.0;          // absurd speed: 25 m per step
  c.limits.accel_mps2 = 1000.0;
  Simulator sim(Parse(kWallAhead), c, 1);
  sim.robot(0).Drive({50.0, 0.0});
  for (int i = 0; i < 10; ++i) sim.Step();
  EXPECT_LT(sim.truth(0).pose.x_m, 5.0);
  EXPECT_EQ(sim.truth(0).collisions, 1);
}

TEST(Simulator, RotatingIntoACornerIsACollision) {
  // Robot wedged near a wall, turning in place: its corners sweep into the wall.
  Simulator sim(Parse("size: [4, 4]\nwalls: [{from: [0, 1.28], to: [4, 1.28]}]\n"
                      "robots: [{pose: [2, 1.0, 0]}]\n"),
                Quiet(), 1);
  sim.robot(0).Drive({0.0, 0.75});
  for (int i = 0; i < 300; ++i) sim.Step();
  EXPECT_EQ(sim.truth(0).collisions, 1);
  EXPECT_GT(sim.truth(0).pose.heading_rad, 0.0);
  EXPECT_LT(sim.truth(0).pose.heading_rad, 0.5);
}

TEST(Simulator, SuddenBoxStopsTheRobotOnlyAfterItAppears) {
  Simulator sim(Parse("size: [10, 4]\nboxes: [{center: [3, 2], size: [0.4, 0.4], appear_at_s: 5}]\n"
                      "robots: [{pose: [1, 2, 0]}]\n"),
                Quiet(), 1);
  // The box is not there yet: the sonar sees nothing ahead.
  for (int i = 0; i < 100; ++i) sim.Step();
  ASSERT_TRUE(sim.last_sonar(0, 3).has_value());
  EXPECT_FALSE(sim.last_sonar(0, 3)->echo);
  for (int i = 0; i < 400; ++i) sim.Step();  // t = 5 s
  sim.robot(0).Drive({0.3, 0.0});
  for (int i = 0; i < 1000; ++i) sim.Step();
  EXPECT_EQ(sim.truth(0).collisions, 1);
  EXPECT_LT(sim.truth(0).pose.x_m, 3.0 - 0.2 - 0.313 + 1e-9);
  EXPECT_TRUE(sim.last_sonar(0, 3)->echo);
}

TEST(Simulator, SonarsFireOneAfterAnother) {
  Simulator sim(Parse(kWallAhead), Quiet(), 1);
  for (int i = 0; i < 32; ++i) sim.Step();  // 320 ms
  const auto readings = sim.robot(0).TakeRanges();
  ASSERT_EQ(readings.size(), 9u);  // t = 0, 40, ..., 320 ms
  for (std::size_t k = 0; k < readings.size(); ++k) {
    EXPECT_EQ(readings[k].transducer, static_cast<int>(k % 8));
    EXPECT_EQ(readings[k].stamp, TimePoint(std::chrono::milliseconds(40 * k)));
  }
  EXPECT_TRUE(sim.robot(0).TakeRanges().empty());
}

TEST(Simulator, CorridorSideSonarsReadTheWalls) {
  Simulator sim(
      Parse("size: [10, 2]\nwalls: [{from: [0, 0], to: [10, 0]}, {from: [0, 2], to: [10, 2]}]\n"
            "robots: [{pose: [2, 1, 0]}]\n"),
      Quiet(), 1);
  for (int i = 0; i < 40; ++i) sim.Step();
  ASSERT_TRUE(sim.last_sonar(0, 0) && sim.last_sonar(0, 7));
  EXPECT_NEAR(sim.last_sonar(0, 0)->range_m, 1.0 - 0.136, 1e-9);  // left, +90 deg
  EXPECT_NEAR(sim.last_sonar(0, 7)->range_m, 1.0 - 0.136, 1e-9);  // right, -90 deg
  // The +-10 deg transducers look down the corridor: grazing walls, no echo.
  EXPECT_FALSE(sim.last_sonar(0, 3)->echo);
  EXPECT_FALSE(sim.last_sonar(0, 4)->echo);
}

TEST(Simulator, RobotsSeeAndHitEachOther) {
  Simulator sim(
      Parse("size: [10, 4]\nrobots: [{name: a, pose: [1, 2, 0]}, {name: b, pose: [3, 2, 180]}]\n"),
      Quiet(), 1);
  for (int i = 0; i < 16; ++i) sim.Step();
  ASSERT_TRUE(sim.last_sonar(0, 3));
  // Front of a at x = 1.313; b's front face at 3 - 0.313: transducer 3 sits at x = 1.245.
  EXPECT_NEAR(sim.last_sonar(0, 3)->range_m, (3 - 0.313) - 1.245, 0.01);
  sim.robot(0).Drive({0.5, 0});
  sim.robot(1).Drive({0.5, 0});
  for (int i = 0; i < 500; ++i) sim.Step();
  EXPECT_EQ(sim.truth(0).collisions, 1);
  EXPECT_EQ(sim.truth(1).collisions, 1);
  EXPECT_FALSE(sim.Footprint(sim.truth(0).pose).Intersects(sim.Footprint(sim.truth(1).pose)));
  EXPECT_LT(sim.truth(0).pose.x_m, sim.truth(1).pose.x_m);
}

TEST(Simulator, SameSeedSameRunDifferentSeedDifferentNoise) {
  auto run = [](std::uint64_t seed) {
    Simulator sim(LoadWorld("builtin:corridor"), SimConfig{}, seed);
    std::vector<double> out;
    sim.robot(0).Drive({0.4, 0.05});
    for (int i = 0; i < 500; ++i) {
      sim.Step();
      for (const auto& r : sim.robot(0).TakeRanges()) out.push_back(r.range_m);
    }
    out.push_back(sim.truth(0).pose.x_m);
    return out;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(Simulator, OdometryStartsAtTheOriginAndFollowsTheWheels) {
  Simulator sim(Parse(kWallAhead), Quiet(), 1);
  sim.robot(0).Drive({0.3, 0.0});
  for (int i = 0; i < 300; ++i) sim.Step();
  const auto odo = sim.robot(0).Odometry();
  EXPECT_NEAR(odo.pose.x_m, sim.truth(0).pose.x_m - 1.0, 1e-9);
  EXPECT_NEAR(odo.pose.y_m, 0.0, 1e-12);
  EXPECT_NEAR(odo.forward_mps, 0.3, 1e-9);
  SimConfig noisy = Quiet();
  noisy.odometry.turn_bias_radps = 0.01;
  Simulator drift(Parse(kWallAhead), noisy, 1);
  drift.robot(0).Drive({0.3, 0.0});
  for (int i = 0; i < 300; ++i) drift.Step();
  EXPECT_NEAR(drift.robot(0).Odometry().pose.heading_rad, 0.01 * 3.0, 1e-6);
  EXPECT_NEAR(drift.truth(0).pose.heading_rad, 0.0, 1e-12);
}

TEST(Simulator, AddRobotRejectsOverlaps) {
  Simulator sim(Parse(kWallAhead), Quiet(), 1);
  EXPECT_THROW_WITH(sim.AddRobot({"c", "p3at", {1.2, 2, 0}}), InputError,
                    "robot 'c': start pose overlaps");
  EXPECT_THROW_WITH(sim.AddRobot({"d", "p3at", {5, 2, 0}}), InputError,
                    "robot 'd': start pose overlaps");
  EXPECT_EQ(sim.AddRobot({"e", "p3at", {3, 2, 0}}), 1);
}

TEST(Simulator, OccupancyMapIsAnObstacle) {
  World w = Parse("size: [4, 4]\nrobots: [{pose: [1, 2, 0]}]\n");
  auto grid = std::make_shared<OccupancyGrid>(200, 200, 0.02, Vec2{0, 0});
  for (int y = 0; y < 200; ++y) grid->Set(150, y, true);  // x = 3 m
  w.grid = grid;
  Simulator sim(w, Quiet(), 1);
  for (int i = 0; i < 16; ++i) sim.Step();
  EXPECT_NEAR(sim.last_sonar(0, 3)->range_m, 3.0 - 1.245, 0.01);
  sim.robot(0).Drive({0.5, 0});
  for (int i = 0; i < 1000; ++i) sim.Step();
  EXPECT_EQ(sim.truth(0).collisions, 1);
  EXPECT_LT(sim.truth(0).pose.x_m, 3.0 - 0.313);
}

}  // namespace
}  // namespace sv
