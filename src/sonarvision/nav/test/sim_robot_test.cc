// The simulated robot in real time: a thread steps the world at the scaled wall clock and hands
// readings, frames and commands across (run under ThreadSanitizer by scripts/test.sh).

#include "sonarvision/nav/sim_robot.h"

#include <gtest/gtest.h>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

TEST(SimulatedRobot, DrivesInRealTimeAndHandsOverReadingsAndFrames) {
  SimulatedRobotConfig c;
  c.time_scale = 20;
  c.end_s = 3.0;
  SimulatedRobot robot(LoadNavWorld("builtin:door"), c);
  const Pose2 start = robot.truth().pose;
  robot.Drive({0.3, 0.0});
  robot.Start();
  std::size_t ranges = 0;
  std::uint64_t frames = 0, last_seq = 0;
  while (!robot.WaitFinished(std::chrono::milliseconds(5))) {
    for (const RangeReading& r : robot.TakeRanges()) {
      EXPECT_GE(r.transducer, 0);
      EXPECT_LT(r.transducer, static_cast<int>(robot.Transducers().size()));
      EXPECT_LE(r.range_m, robot.MaxRange_m());
      ++ranges;
    }
    if (auto f = robot.TakeFrame()) {
      EXPECT_GT(f->sequence, last_seq);  // the newest frame, never an old one again
      last_seq = f->sequence;
      EXPECT_EQ(f->image.width, c.run.camera.width);
      ++frames;
    }
  }
  robot.Stop();
  robot.Stop();  // idempotent
  EXPECT_NEAR(robot.sim_time_s(), 3.0, 0.011);
  // Sonars fire one after another every 40 ms: 75 readings in 3 s (a few may be in flight).
  ranges += robot.TakeRanges().size();
  EXPECT_NEAR(static_cast<double>(ranges), 75.0, 2.0);
  // 15 Hz of robot time: 45 frames rendered; the reader above took most of them.
  EXPECT_NEAR(static_cast<double>(robot.frames_rendered()), 45.0, 1.0);
  EXPECT_GT(frames, 10u);
  // 0.3 m/s for 3 s, less the acceleration: the truth and the odometry agree.
  const RobotTruth t = robot.truth();
  const double moved = (t.pose.position() - start.position()).Norm();
  EXPECT_GT(moved, 0.7);
  EXPECT_LT(moved, 0.91);
  EXPECT_NEAR(robot.Odometry().pose.position().Norm(), moved, 0.05);
  EXPECT_EQ(t.collisions, 0);
}

TEST(SimulatedRobot, BadSettingsAreClearErrors) {
  SimulatedRobotConfig c;
  c.time_scale = 0;
  EXPECT_THROW_WITH(SimulatedRobot(LoadNavWorld("builtin:door"), c), InputError,
                    "--time-scale: must be in (0, 1000]");
  c.time_scale = 1;
  World empty = LoadNavWorld("builtin:door");
  empty.robots.clear();
  EXPECT_THROW_WITH(SimulatedRobot(empty, c), InputError, "the world has no robot");
}

TEST(SimulatedRobot, RunsUntilStoppedWithoutAnEnd) {
  SimulatedRobotConfig c;
  c.time_scale = 50;
  c.camera = false;
  SimulatedRobot robot(LoadNavWorld("builtin:corridor"), c);
  robot.Start();
  EXPECT_FALSE(robot.WaitFinished(std::chrono::milliseconds(100)));
  robot.Stop();
  EXPECT_GT(robot.sim_time_s(), 1.0);  // 100 ms of wall time at 50x, less start-up
  EXPECT_EQ(robot.frames_rendered(), 0u);
  EXPECT_FALSE(robot.TakeFrame().has_value());
}

}  // namespace
}  // namespace sv
