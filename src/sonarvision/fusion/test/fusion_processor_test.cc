#include "sonarvision/fusion/fusion_processor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/fusion/test/fixes.h"

namespace sv {
namespace {

using test::At;
using test::ConstantPolicy;
using test::DoorAhead;
using test::Open;

TEST(FusionProcessor, DrivesAtCruiseSpeedWhenThePathIsOpen) {
  ConstantPolicy p(0.0);
  FusionProcessor c({}, &p);
  const FusionStep s = c.Step(Open(0.0), std::nullopt, At(0.05));
  EXPECT_TRUE(s.ranges_fresh);
  EXPECT_FALSE(s.landmark_fresh);
  EXPECT_DOUBLE_EQ(s.command.forward_mps, 0.4);
  EXPECT_FALSE(s.safety_acted);
  EXPECT_TRUE(std::isinf(s.path_m));
}

TEST(FusionProcessor, SlowsForWhatIsInThePathAndStopsWithoutFreshRanges) {
  ConstantPolicy p(0.2);
  FusionProcessor c({}, &p);
  // Before any ranges: held still, not counted (the sonar warming up).
  FusionStep warm = c.Step(std::nullopt, std::nullopt, At(0.0));
  EXPECT_EQ(warm.command, (DriveCommand{0.0, 0.0}));
  EXPECT_FALSE(warm.safety_acted);
  RangeFix r = Open(0.0);
  r.range_m[3] = 0.9;  // +10 deg transducer at (0.245, 0.027): the point is in the path
  const FusionStep s = c.Step(r, std::nullopt, At(0.05));
  EXPECT_NEAR(s.path_m, 0.245 + 0.9 * std::cos(0.1745) - 0.313, 1e-3);
  EXPECT_GT(s.command.forward_mps, 0.0);
  EXPECT_LT(s.command.forward_mps, 0.3);
  // Ranges 0.8 s old are stale: everything stops and the safety layer says so.
  const FusionStep stale = c.Step(r, std::nullopt, At(0.8));
  EXPECT_FALSE(stale.ranges_fresh);
  EXPECT_EQ(stale.command, (DriveCommand{0.0, 0.0}));
  EXPECT_TRUE(stale.safety_acted);
  EXPECT_EQ(c.safety_interventions(), 1);
  c.Step(std::nullopt, std::nullopt, At(0.9));  // still acting: the same intervention
  EXPECT_EQ(c.safety_interventions(), 1);
  EXPECT_EQ(c.safety_ticks(), 2);
  c.Step(Open(1.0), std::nullopt, At(1.0));
  c.Step(std::nullopt, std::nullopt, At(1.9));  // a new one
  EXPECT_EQ(c.safety_interventions(), 2);
}

TEST(FusionProcessor, StaleLandmarksAreMissingAndBadPolicyOutputIsIgnored) {
  ConstantPolicy p(std::numeric_limits<double>::quiet_NaN());
  FusionProcessor c({}, &p);
  LandmarkFix l;
  l.source = LandmarkSource::kDetected;
  l.left_uv = {-0.1, -0.1};
  l.right_uv = {0.1, -0.1};
  l.stamp = At(0.0);
  FusionStep s = c.Step(Open(0.5), l, At(0.5));
  EXPECT_TRUE(s.landmark_fresh);
  EXPECT_TRUE(p.saw_landmark);
  EXPECT_DOUBLE_EQ(s.command.turn_radps, 0.0);
  EXPECT_DOUBLE_EQ(s.inputs[8], -0.1);
  s = c.Step(Open(0.7), l, At(0.7));  // 0.7 s old > 0.6 s
  EXPECT_FALSE(s.landmark_fresh);
  EXPECT_DOUBLE_EQ(s.inputs[9], 1.0);    // not-seen code at t
  EXPECT_DOUBLE_EQ(s.inputs[21], -0.1);  // seen at t-1
}

TEST(FusionProcessor, VariantsSeeOnlyTheirSensor) {
  ConstantPolicy p(0.0);
  FusionConfig vision;
  vision.use_sonar = false;
  FusionProcessor c(vision, &p);
  RangeFix r = Open(0.0);
  r.range_m[3] = 0.12;
  const FusionStep s = c.Step(r, std::nullopt, At(0.05));
  EXPECT_FALSE(p.saw_ranges);
  EXPECT_FALSE(s.safety_acted);  // a camera-only robot has no sonar safety
  EXPECT_GT(s.command.forward_mps, 0.0);
  EXPECT_DOUBLE_EQ(s.inputs[3], 1.0);
}

TEST(FusionProcessor, ConfigErrorsNameTheField) {
  FusionConfig c;
  c.speed.slow_m = 0.1;
  ConstantPolicy p(0);
  try {
    FusionProcessor f(c, &p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "speed.stop_m, speed.slow_m: need 0 <= stop_m < slow_m");
  }
  EXPECT_THROW_WITH(FusionProcessor(FusionConfig{}, nullptr), InputError, "no steering policy");
}

}  // namespace
}  // namespace sv
