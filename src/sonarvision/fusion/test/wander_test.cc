#include "sonarvision/fusion/wander.h"

#include <gtest/gtest.h>

namespace sv {
namespace {

SensorSnapshot Snap(std::vector<double> ranges, double t_s = 0.0) {
  SensorSnapshot s;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    s.latest_ranges.push_back(RangeReading{static_cast<int>(i), ranges[i], true, {}});
  }
  s.now = TimePoint(FromSeconds(t_s));
  return s;
}

TEST(Wander, DrivesForwardWhenClear) {
  WanderController c({}, Rng(1));
  const DriveCommand cmd = c.Step(Snap({5, 5, 5, 5, 5, 5, 5, 5}));
  EXPECT_NEAR(cmd.forward_mps, 0.4, 1e-12);
  EXPECT_LE(std::abs(cmd.turn_radps), 0.15 + 1e-12);
}

TEST(Wander, TurnsInPlaceTowardTheOpenSideAndHolds) {
  WanderController c({}, Rng(1));
  DriveCommand cmd = c.Step(Snap({0.8, 0.8, 0.4, 0.3, 0.3, 0.4, 3.0, 3.0}));
  EXPECT_EQ(cmd.forward_mps, 0.0);
  EXPECT_LT(cmd.turn_radps, 0.0);  // right is open
  // Even when the left now looks a little more open, it keeps turning right until clear.
  cmd = c.Step(Snap({3.0, 3.0, 0.45, 0.45, 0.45, 0.45, 0.8, 0.8}, 0.1));
  EXPECT_LT(cmd.turn_radps, 0.0);
  cmd = c.Step(Snap({3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0}, 0.2));
  EXPECT_GT(cmd.forward_mps, 0.0);
}

TEST(Wander, SteersAwayFromTheNearerWall) {
  WanderConfig cfg;
  cfg.wander_radps = 1e-9;
  WanderController c(cfg, Rng(1));
  const DriveCommand cmd = c.Step(Snap({0.4, 0.5, 3, 3, 3, 3, 1.4, 1.5}));
  EXPECT_LT(cmd.turn_radps, 0.0);  // wall on the left: turn right
}

TEST(Wander, MissingReadingsCountAsClear) {
  WanderController c({}, Rng(1));
  SensorSnapshot s;
  s.latest_ranges.resize(8);
  EXPECT_GT(c.Step(s).forward_mps, 0.0);
}

}  // namespace
}  // namespace sv
