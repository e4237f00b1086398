#include "sonarvision/sim/simulator.h"

#include <gtest/gtest.h>

#include "sonarvision/core/error.h"
#include "sonarvision/core/rng.h"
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

// Steps `sim` once and checks that each robot's minimum clearance is exactly Clearance() at its
// new pose, searched out to its previous minimum (the minimum stays where it was 0); counts the
// robots whose minimum fell and those whose positive minimum stood.
::testing::AssertionResult StepKeepsMinimumClearanceExact(Simulator& sim, int* lowered = nullptr,
                                                          int* stood = nullptr) {
  std::vector<double> before;
  for (int i = 0; i < sim.robot_count(); ++i) before.push_back(sim.truth(i).min_clearance_m);
  sim.Step();
  for (int i = 0; i < sim.robot_count(); ++i) {
    const double m = before[std::size_t(i)];
    const double expected = m > 0.0 ? sim.Clearance(sim.Footprint(sim.truth(i).pose), i, m) : m;
    if (sim.truth(i).min_clearance_m != expected)
      return ::testing::AssertionFailure()
             << "robot " << i << ": minimum " << sim.truth(i).min_clearance_m << ", expected "
             << expected;
    if (lowered && expected < m) ++*lowered;
    if (stood && m > 0.0 && expected == m) ++*stood;
  }
  return ::testing::AssertionSuccess();
}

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

TEST(Simulator, BoxAppearingMidStepStopsARobotThatSkippedStaticChecks) {
  // The box appears half-way through the first step, 14 cm ahead of the robot's front: the
  // static distance bound taken at the start of that step (before the box) must not let the
  // robot drive into it unchecked afterwards.
  Simulator sim(Parse("size: [10, 4]\nboxes: [{center: [1.65, 2], size: [0.4, 0.4], "
                      "appear_at_s: 0.005}]\nrobots: [{pose: [1, 2, 0]}]\n"),
                Quiet(), 1);
  sim.robot(0).Drive({0.3, 0.0});
  for (int i = 0; i < 300; ++i) sim.Step();
  EXPECT_EQ(sim.truth(0).collisions, 1);
  EXPECT_TRUE(sim.truth(0).stalled);
  EXPECT_LT(sim.truth(0).pose.x_m, 1.45 - 0.313 + 1e-9);
  EXPECT_GT(sim.truth(0).pose.x_m, 1.45 - 0.313 - 0.002);
}

TEST(Simulator, MinimumClearanceStaysExactWhileBoxesAppear) {
  // Boxes appear mid-step near driving robots: each robot's minimum clearance is still exactly
  // Clearance() at its pose after every step, the skips included.
  World w = Parse(
      "size: [6, 4]\nwalls: [{from: [0, 0], to: [6, 0]}, {from: [6, 0], to: [6, 4]},"
      " {from: [6, 4], to: [0, 4]}, {from: [0, 4], to: [0, 0]}]\n"
      "boxes: [{center: [2.2, 1.0], size: [0.3, 0.3], appear_at_s: 1.005},"
      " {center: [4.0, 3.0], size: [0.4, 0.2], appear_at_s: 2.5},"
      " {center: [3.0, 2.0], size: [0.2, 0.2], appear_at_s: 4.0025}]\n"
      "robots: [{pose: [1, 1, 0]}, {pose: [3, 3, 3.1]}, {pose: [1.5, 2.5, -0.4]}]\n");
  Simulator sim(w, Quiet(), 2);
  int lowered = 0, stood = 0;
  for (int step = 0; step < 800; ++step) {
    if (step % 60 == 0) {
      for (int i = 0; i < sim.robot_count(); ++i) {
        sim.robot(i).Drive({0.3, ((step / 60 + i) % 3 - 1) * 0.4});
      }
    }
    ASSERT_TRUE(StepKeepsMinimumClearanceExact(sim, &lowered, &stood)) << "step " << step;
  }
  EXPECT_GT(lowered, 5);
  EXPECT_GT(stood, 500);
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

TEST(Simulator, TakingRangesEveryStepLosesAndReordersNone) {
  // Most steps fire nothing; a take then returns empty without touching what comes next.
  Simulator each(Parse(kWallAhead), Quiet(), 1), once(Parse(kWallAhead), Quiet(), 1);
  std::vector<RangeReading> taken;
  for (int i = 0; i < 32; ++i) {
    each.Step();
    once.Step();
    for (const RangeReading& r : each.robot(0).TakeRanges()) taken.push_back(r);
  }
  const std::vector<RangeReading> all = once.robot(0).TakeRanges();
  ASSERT_EQ(taken.size(), all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    EXPECT_EQ(taken[k].transducer, all[k].transducer);
    EXPECT_EQ(taken[k].range_m, all[k].range_m);
    EXPECT_EQ(taken[k].stamp, all[k].stamp);
  }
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

TEST(Simulator, ClearanceIsTheLeastDistanceToTheMapAndEveryOtherRobot) {
  // Robots packed at random among map cells: Clearance() (which passes over blocks, cells,
  // robots and edges that cannot lower its best) equals the minimum over every occupied cell
  // and every edge of every other robot.
  World w = Parse("size: [6, 6]\n");
  auto grid = std::make_shared<OccupancyGrid>(300, 300, 0.02, Vec2{0, 0});
  Rng rng(21);
  for (int k = 0; k < 30; ++k) {
    const int x = int(rng.UniformInt(300)), y = int(rng.UniformInt(300));
    for (int iy = y; iy < std::min(300, y + 1 + int(rng.UniformInt(30))); ++iy)
      for (int ix = x; ix < std::min(300, x + 1 + int(rng.UniformInt(8))); ++ix)
        grid->Set(ix, iy, true);
  }
  w.grid = grid;
  Simulator sim(w, Quiet(), 1);
  for (int tries = 0; sim.robot_count() < 25 && tries < 5000; ++tries) {
    const Pose2 p{rng.Uniform(0.5, 5.5), rng.Uniform(0.5, 5.5), rng.Uniform(-kPi, kPi)};
    if (!sim.Collides(sim.Footprint(p), -1)) sim.AddRobot({"r", "p3at", p});
  }
  ASSERT_EQ(sim.robot_count(), 25);
  const double res = 0.02;
  int lowered_by_robots = 0;
  for (int i = 0; i < sim.robot_count(); ++i) {
    for (double radius : {0.05, 0.3, 1.0, 2.0}) {
      const OrientedBox box = sim.Footprint(sim.truth(i).pose);
      const BoxTester tester(box);
      double cells = radius;
      for (int iy = 0; iy < 300; ++iy) {
        for (int ix = 0; ix < 300; ++ix) {
          if (!grid->Occupied(ix, iy)) continue;
          const Vec2 l = tester.ToLocal({(ix + 0.5) * res, (iy + 0.5) * res});
          const double dx = std::max(0.0, std::abs(l.x) - box.half_length_m);
          const double dy = std::max(0.0, std::abs(l.y) - box.half_width_m);
          cells = std::min(cells, std::max(0.0, std::hypot(dx, dy) - res / 2));
        }
      }
      double robots = cells;
      for (int j = 0; j < sim.robot_count(); ++j) {
        if (j == i) continue;
        const BoxTester other(sim.Footprint(sim.truth(j).pose));
        const Vec2* c = other.corners();
        for (int e = 0; e < 4; ++e)
          robots = std::min(robots, tester.DistanceToSegment({c[e], c[(e + 1) % 4]}));
      }
      ASSERT_EQ(sim.Clearance(box, i, radius), robots) << "robot " << i << " radius " << radius;
      lowered_by_robots += robots < cells;
    }
  }
  EXPECT_GT(lowered_by_robots, 10);
}

TEST(Simulator, MinimumClearanceIsTheLeastClearanceOfEveryStep) {
  // Robots driving and turning among map walls, boxes and each other: after every step each
  // robot's minimum clearance is exactly Clearance() at its pose searched out to the previous
  // minimum (the steps where the minimum provably stands skip that search).
  World w = Parse("size: [8, 6]\n");
  auto grid = std::make_shared<OccupancyGrid>(400, 300, 0.02, Vec2{0, 0});
  auto fill = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) grid->Set(x, y, true);
  };
  fill(0, 0, 400, 5);
  fill(0, 295, 400, 300);
  fill(0, 0, 5, 300);
  fill(395, 0, 400, 300);
  fill(190, 60, 200, 240);  // a partition
  fill(90, 120, 130, 150);  // furniture
  fill(280, 200, 320, 230);
  w.grid = grid;
  SimConfig cfg = Quiet();
  Simulator sim(w, cfg, 3);
  const Pose2 starts[] = {{1.0, 1.0, 0.3}, {1.2, 4.5, -0.5}, {5.0, 1.2, 2.0},
                          {6.5, 5.0, 3.0}, {3.0, 3.0, 1.0},  {5.5, 3.0, -2.0}};
  for (const Pose2& p : starts) sim.AddRobot({"r", "p3at", p});
  int lowered = 0, stood = 0;
  for (int step = 0; step < 1500; ++step) {
    if (step % 50 == 0) {
      for (int i = 0; i < sim.robot_count(); ++i) {
        const double turn = ((step / 50 + i) % 3 - 1) * 0.5;
        sim.robot(i).Drive({0.4, turn});
      }
    }
    ASSERT_TRUE(StepKeepsMinimumClearanceExact(sim, &lowered, &stood)) << "step " << step;
  }
  EXPECT_GT(lowered, 20);
  EXPECT_GT(stood, 1000);
}

TEST(Simulator, MinimumClearanceStaysExactForRobotsPushingEachOther) {
  // Two robots drive into each other and keep pushing (standing still, a bisection gap apart);
  // a third one comes to them later and a fourth one turns on the spot beside them. Each robot's
  // minimum stays exactly Clearance() at its pose, searched out to the previous minimum.
  World w = Parse("size: [12, 6]\n");
  Simulator sim(w, Quiet(), 5);
  sim.AddRobot({"a", "p3at", {3.0, 3.0, 0.0}});
  sim.AddRobot({"b", "p3at", {5.0, 3.0, kPi}});
  sim.AddRobot({"c", "p3at", {7.0, 3.05, kPi}});
  sim.AddRobot({"d", "p3at", {4.0, 4.2, 0.0}});
  int pushing = 0;
  for (int step = 0; step < 1000; ++step) {
    sim.robot(0).Drive({0.3, 0.0});
    sim.robot(1).Drive({0.3, 0.0});
    sim.robot(2).Drive({step > 300 ? 0.4 : 0.0, 0.0});
    sim.robot(3).Drive({0.0, step > 500 ? 0.5 : 0.0});
    ASSERT_TRUE(StepKeepsMinimumClearanceExact(sim)) << "step " << step;
    pushing += sim.truth(0).stalled && sim.truth(1).stalled;
  }
  EXPECT_GT(pushing, 100);
  EXPECT_GE(sim.truth(2).collisions, 1);
}

TEST(Simulator, CrowdedRobotsNeverOverlapAndKeepTheirMinimumClearanceExact) {
  // 70 robots (the index's cells, and each robot's bound on its gap to the others) driving at
  // random in a small walled map, some moved by hand now and then: after every step no two
  // footprints overlap (tested pair by pair), and every minimum clearance is exactly Clearance()
  // at the robot's pose searched out to the previous minimum.
  World w = Parse("size: [7, 7]\n");
  auto grid = std::make_shared<OccupancyGrid>(350, 350, 0.02, Vec2{0, 0});
  auto fill = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) grid->Set(x, y, true);
  };
  fill(0, 0, 350, 5);
  fill(0, 345, 350, 350);
  fill(0, 0, 5, 350);
  fill(345, 0, 350, 350);
  fill(170, 100, 180, 250);
  w.grid = grid;
  Simulator sim(w, Quiet(), 11);
  Rng rng(23);
  // On a lattice of 1.1 m, a little over the bound's reach apart, facing anywhere.
  for (int i = 0; i < 36; ++i) {
    const Pose2 p{0.6 + 1.1 * (i % 6) + (i / 6 % 2) * 0.3, 0.6 + 1.1 * (i / 6),
                  rng.Uniform(-kPi, kPi)};
    if (!sim.Collides(sim.Footprint(p), -1)) sim.AddRobot({"r", "p3at", p});
  }
  int moved_by_hand = 0;
  for (int step = 0; step < 1200; ++step) {
    for (int i = 0; i < sim.robot_count(); ++i) {
      if ((step + 7 * i) % 40 == 0)
        sim.robot(i).Drive({rng.Uniform(-0.3, 0.6), rng.Uniform(-0.75, 0.75)});
    }
    if (step % 150 == 75) {
      // Just ahead of another robot, facing it (the first such pose that is free).
      for (int k = 1; k < sim.robot_count(); ++k) {
        const Pose2& o = sim.truth(k).pose;
        const Pose2 p{o.x_m + 0.8 * std::cos(o.heading_rad), o.y_m + 0.8 * std::sin(o.heading_rad),
                      o.heading_rad + kPi};
        if (sim.Teleport(0, p)) {
          ++moved_by_hand;
          break;
        }
      }
      sim.robot(0).Drive({0.5, 0.0});
    }
    ASSERT_TRUE(StepKeepsMinimumClearanceExact(sim)) << "step " << step;
    for (int i = 0; i < sim.robot_count(); ++i) {
      const OrientedBox a = sim.Footprint(sim.truth(i).pose);
      for (int j = i + 1; j < sim.robot_count(); ++j) {
        ASSERT_FALSE(a.Intersects(sim.Footprint(sim.truth(j).pose)))
            << "step " << step << ": robots " << i << " and " << j;
      }
    }
  }
  int collisions = 0;
  for (int i = 0; i < sim.robot_count(); ++i) collisions += sim.truth(i).collisions;
  EXPECT_GT(collisions, 40);
  EXPECT_GT(moved_by_hand, 2);
}

TEST(Simulator, OdometryIsTheUnicycleIntegralOfTheWheelsBitForBit) {
  // Turning circles in the open (the heading wraps past +-pi many times), straight runs and
  // stops: every step's odometry is IntegrateUnicycle() of the last one at the wheels' speeds.
  World w = Parse("size: [20, 20]\n");
  Simulator sim(w, Quiet(), 2);
  sim.AddRobot({"a", "p3at", {10.0, 10.0, 0.0}});
  Pose2 expected = sim.robot(0).Odometry().pose;
  const double dt = ToSeconds(sim.config().step);
  for (int step = 0; step < 3000; ++step) {
    const int phase = step / 300;
    sim.robot(0).Drive({phase % 3 == 2 ? 0.0 : 0.2, phase % 3 == 1 ? 0.0 : 1.2 - 0.3 * phase});
    sim.Step();
    const DriveState d = sim.truth(0).drive;
    if (d.forward_mps != 0.0 || d.turn_radps != 0.0) {
      expected = IntegrateUnicycle(expected, d.forward_mps, d.turn_radps, dt);
    }
    const Pose2 got = sim.robot(0).Odometry().pose;
    ASSERT_EQ(got, expected) << "step " << step;
  }
  EXPECT_EQ(sim.truth(0).collisions, 0);
}

TEST(Simulator, RobotsPushingIntoTheMapStayPutAndIntegrateNoOdometry) {
  // Robots driving and turning into a thick map wall, and one turning on the spot into a
  // corner: once stalled, each step restarts from standing, meets the wall at once and leaves
  // the robot where it stood, bit for bit, its odometry IntegrateUnicycle() over no time at the
  // wheels' speeds of that step.
  World w = Parse("size: [6, 4]\n");
  auto grid = std::make_shared<OccupancyGrid>(300, 200, 0.02, Vec2{0, 0});
  for (int y = 0; y < 200; ++y) {
    for (int x = 200; x < 220; ++x) grid->Set(x, y, true);  // x in [4.0, 4.4]
  }
  for (int x = 0; x < 300; ++x) {
    for (int y = 160; y < 180; ++y) grid->Set(x, y, true);  // y in [3.2, 3.6]
  }
  w.grid = grid;
  Simulator sim(w, Quiet(), 1);
  const DriveCommand cmds[] = {{0.4, 0.0}, {0.3, 0.2}, {0.5, -0.3}, {0.0, 0.6}};
  sim.AddRobot({"a", "p3at", {3.0, 1.0, 0.0}});
  sim.AddRobot({"b", "p3at", {3.0, 2.2, 0.1}});
  sim.AddRobot({"c", "p3at", {1.0, 2.2, 1.4}});
  sim.AddRobot({"d", "p3at", {3.6, 2.8, 0.0}});
  for (int i = 0; i < 4; ++i) sim.robot(i).Drive(cmds[i]);
  const double dt = ToSeconds(sim.config().step);
  std::vector<Pose2> pose(4), odom(4);
  int stalled_steps = 0;
  for (int step = 0; step < 1500; ++step) {
    for (int i = 0; i < 4; ++i) {
      pose[std::size_t(i)] = sim.truth(i).pose;
      odom[std::size_t(i)] = sim.robot(i).Odometry().pose;
    }
    std::vector<bool> was_stalled(4);
    for (int i = 0; i < 4; ++i) was_stalled[std::size_t(i)] = sim.truth(i).stalled;
    sim.Step();
    for (int i = 0; i < 4; ++i) {
      if (!was_stalled[std::size_t(i)] || !sim.truth(i).stalled) continue;
      ++stalled_steps;
      // From standing, the wheels reach one step's acceleration before the wall stops them.
      const DriveState d = StepDrive({0.0, 0.0}, cmds[i], sim.config().limits, dt);
      ASSERT_EQ(sim.truth(i).pose, pose[std::size_t(i)]) << "robot " << i << " step " << step;
      ASSERT_EQ(sim.robot(i).Odometry().pose,
                IntegrateUnicycle(odom[std::size_t(i)], d.forward_mps, d.turn_radps, 0.0))
          << "robot " << i << " step " << step;
    }
  }
  for (int i = 0; i < 4; ++i) EXPECT_GE(sim.truth(i).collisions, 1) << "robot " << i;
  EXPECT_GT(stalled_steps, 3000);
}

TEST(Simulator, RayCastsAmongManyRobotsMatchEveryRobotTested) {
  // 300 standing robots (the index's cells, not one by one): every ray's hit is the one of a
  // test against every other robot's footprint, distance and normal alike.
  World w = Parse("size: [40, 40]\n");
  Simulator sim(w, Quiet(), 4);
  Rng rng(17);
  std::vector<BoxTester> boxes;
  while (sim.robot_count() < 300) {
    const Pose2 p{rng.Uniform(1, 39), rng.Uniform(1, 39), rng.Uniform(-kPi, kPi)};
    if (sim.Collides(sim.Footprint(p), -1)) continue;
    sim.AddRobot({"r", "p3at", p});
    boxes.emplace_back(sim.Footprint(p));
  }
  int hits = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 o{rng.Uniform(-1, 41), rng.Uniform(-1, 41)};
    const Vec2 d =
        k % 5 == 0 ? Vec2{k % 2 ? 1.0 : -1.0, 0.0} : UnitFromAngle(rng.Uniform(-kPi, kPi));
    const int ignore = k % sim.robot_count();
    std::optional<SurfaceHit> want;
    double reach = 5.0;
    for (int i = 0; i < sim.robot_count(); ++i) {
      SurfaceHit h;
      if (i != ignore && boxes[std::size_t(i)].Ray(o, d, reach, &h.distance_m, &h.normal) &&
          h.distance_m < reach) {
        want = h;
        reach = h.distance_m;
      }
    }
    const std::optional<SurfaceHit> got = sim.CastRay(o, d, 5.0, ignore);
    ASSERT_EQ(got.has_value(), want.has_value()) << "ray " << k;
    if (!want) continue;
    ++hits;
    EXPECT_EQ(got->distance_m, want->distance_m) << "ray " << k;
    EXPECT_EQ(got->normal, want->normal) << "ray " << k;
  }
  EXPECT_GT(hits, 500);
}

TEST(Simulator, SonarReadingsAmongManyRobotsAreThoseOfRayByRayCasts) {
  // 300 standing robots among walls and a map: the sonar gathers the robots near each firing's
  // beam once; every reading's true range and cause are those of the sonar model firing through
  // CastRay() ray by ray (a hard incidence step and no noise make them depend on geometry only).
  World w = Parse(
      "size: [30, 30]\nwalls: [{from: [10, 2], to: [10, 20]}, {from: [3, 25], to: [27, 22]}]\n");
  auto grid = std::make_shared<OccupancyGrid>(1500, 1500, 0.02, Vec2{0.0, 0.0});
  for (int i = 0; i < 1200; ++i) {
    grid->Set(200 + i, 1000, true);
    grid->Set(1300, 100 + i / 2, true);
    grid->Set(300 + i / 3, 200 + i, true);
  }
  w.grid = grid;
  SimConfig c = Quiet();
  c.sonar.incidence_softness = Angle::Degrees(0);
  c.sonar.edge_echoes = false;
  Simulator sim(w, c, 4);
  Rng rng(23);
  while (sim.robot_count() < 300) {
    const Pose2 p{rng.Uniform(1, 29), rng.Uniform(1, 29), rng.Uniform(-kPi, kPi)};
    if (sim.Collides(sim.Footprint(p), -1)) continue;
    sim.AddRobot({"r", "p3at", p});
  }
  const SonarModel model(c.sonar);
  int readings = 0, robot_echoes = 0;
  for (int step = 0; step < 30; ++step) {
    sim.Step();
    for (int i = 0; i < sim.robot_count(); ++i) {
      const Pose2& pose = sim.truth(i).pose;
      for (std::size_t k = 0; k < sim.transducers().size(); ++k) {
        const auto& got = sim.last_sonar(i, int(k));
        if (!got) continue;
        const TransducerPose& tp = sim.transducers()[k];
        const Vec2 at = pose.Transform(tp.position_m);
        Rng unused(1);
        const SonarMeasurement want = model.Fire(
            {at.x, at.y, pose.heading_rad + tp.heading_rad},
            [&](Vec2 o, Vec2 d, double m) { return sim.CastRay(o, d, m, i); }, unused);
        ASSERT_EQ(got->true_range_m, want.true_range_m) << "robot " << i << " sonar " << k;
        ASSERT_EQ(got->cause, want.cause) << "robot " << i << " sonar " << k;
        ++readings;
        robot_echoes += want.echo && want.true_range_m < 1.0;
      }
    }
  }
  EXPECT_GT(readings, 20000);
  EXPECT_GT(robot_echoes, 1000);
}

}  // namespace
}  // namespace sv
