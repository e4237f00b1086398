#include "sonarvision/fusion/teacher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "sonarvision/core/error.h"
#include "sonarvision/fusion/test/fixes.h"

namespace sv {
namespace {

using test::At;
using test::ConstantPolicy;
using test::DoorAhead;
using test::Open;

TEST(Teacher, HeadsForTheDoorAxisAndRoundObstacles) {
  TeacherPolicy t;
  FusionInputs x{};
  RangeFix r = Open(0.0);
  // A door 3 m ahead, 0.5 m to the left, square to the robot: turn left.
  auto fix = [](double lateral_m, double depth_m) {
    LandmarkFix l;
    l.source = LandmarkSource::kDetected;
    l.left_uv = {-(lateral_m + 0.6) / depth_m, -0.3 / depth_m};
    l.right_uv = {-(lateral_m - 0.6) / depth_m, -0.3 / depth_m};
    return l;
  };
  LandmarkFix l = fix(0.5, 3.0);
  EXPECT_GT(t.TurnRadps(x, &r, &l), 0.1);
  l = fix(-0.5, 3.0);
  EXPECT_LT(t.TurnRadps(x, &r, &l), -0.1);
  l = fix(0.0, 3.0);
  EXPECT_NEAR(t.TurnRadps(x, &r, &l), 0.0, 1e-9);
  // An obstacle 0.5 m ahead and open to the right: go round to the right.
  r.range_m[3] = r.range_m[4] = 0.8;
  r.range_m[2] = 1.0;
  EXPECT_LT(t.TurnRadps(x, &r, &l), -0.1);
  // Centred in an empty corridor: straight on.
  RangeFix c = Open(0.0);
  c.range_m[0] = c.range_m[7] = 1.0;
  EXPECT_NEAR(t.TurnRadps(x, &c, nullptr), 0.0, 1e-9);
  c.range_m[0] = 0.6;  // nearer the left wall: turn right
  EXPECT_LT(t.TurnRadps(x, &c, nullptr), 0.0);
}

}  // namespace
}  // namespace sv
