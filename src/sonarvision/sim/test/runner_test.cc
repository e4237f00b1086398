#include "sonarvision/sim/runner.h"

#include <gtest/gtest.h>

#include "sonarvision/core/error.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

class CountingController final : public Controller {
 public:
  DriveCommand Step(const SensorSnapshot& s) override {
    stamps.push_back(ToSeconds(s.now));
    return {0.2, 0.0};
  }
  std::vector<double> stamps;
};

World Open() {
  return ParseWorldYaml("size: [10, 10]\nrobots: [{pose: [1, 5, 0]}]\n", "open.yaml", ".");
}

TEST(Runner, CallsTheControllerEveryControlPeriodInVirtualTime) {
  Simulator sim(Open(), SimConfig{}, 1);
  CountingController c;
  RunOptions o;
  o.duration = std::chrono::seconds(2);
  const RunResult r = RunClosedLoop(sim, {&c}, o);
  EXPECT_DOUBLE_EQ(r.sim_time_s, 2.0);
  ASSERT_EQ(c.stamps.size(), 20u);
  for (std::size_t i = 0; i < c.stamps.size(); ++i) EXPECT_NEAR(c.stamps[i], 0.1 * i, 1e-9);
  EXPECT_EQ(r.robots[0].trace.size(), 21u);  // every 100 ms, both ends included
  EXPECT_GT(r.robots[0].distance_m, 0.2);
}

TEST(Runner, RealTimeKeepsPaceWithTheWallClock) {
  Simulator sim(Open(), SimConfig{}, 1);
  CountingController c;
  WallClock wall;
  RunOptions o;
  o.duration = std::chrono::milliseconds(300);
  o.realtime = true;
  o.wall = &wall;
  const RunResult r = RunClosedLoop(sim, {&c}, o);
  EXPECT_DOUBLE_EQ(r.sim_time_s, 0.3);
  EXPECT_GE(r.wall_time_s, 0.29);
  EXPECT_LT(r.wall_time_s, 2.0);
}

TEST(Runner, StopConditionEndsTheRun) {
  Simulator sim(Open(), SimConfig{}, 1);
  CountingController c;
  RunOptions o;
  o.duration = std::chrono::seconds(60);
  o.stop = [](const Simulator& s) { return s.truth(0).pose.x_m > 1.5; };
  const RunResult r = RunClosedLoop(sim, {&c}, o);
  EXPECT_LT(r.sim_time_s, 10.0);
  EXPECT_GT(sim.truth(0).pose.x_m, 1.5);
}

TEST(Runner, ValidatesOptions) {
  Simulator sim(Open(), SimConfig{}, 1);
  RunOptions o;
  o.realtime = true;
  try {
    RunClosedLoop(sim, {}, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "real time needs a wall clock");
  }
}

}  // namespace
}  // namespace sv
