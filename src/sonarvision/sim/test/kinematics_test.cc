#include "sonarvision/sim/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sv {
namespace {

TEST(Kinematics, AccelerationIsBounded) {
  const DriveLimits l;
  DriveState s;
  for (int i = 0; i < 100; ++i) s = StepDrive(s, {1.0, 0.0}, l, 0.01);
  EXPECT_NEAR(s.forward_mps, 0.3, 1e-9);  // 1 s at 0.3 m/s^2
  for (int i = 0; i < 200; ++i) s = StepDrive(s, {1.0, 0.0}, l, 0.01);
  EXPECT_NEAR(s.forward_mps, 0.6, 1e-9);  // capped at max
  for (int i = 0; i < 50; ++i) s = StepDrive(s, {0.0, 0.0}, l, 0.01);
  EXPECT_NEAR(s.forward_mps, 0.3, 1e-9);  // decelerates at 0.6 m/s^2
}

TEST(Kinematics, TurnRateIsCappedAndNaNIsStop) {
  const DriveLimits l;
  DriveState s;
  for (int i = 0; i < 200; ++i) s = StepDrive(s, {0.0, 5.0}, l, 0.01);
  EXPECT_NEAR(s.turn_radps, 0.75, 1e-9);
  for (int i = 0; i < 200; ++i) {
    s = StepDrive(s, {std::numeric_limits<double>::quiet_NaN(), 0.0}, l, 0.01);
  }
  EXPECT_EQ(s.turn_radps, 0.0);
  EXPECT_EQ(s.forward_mps, 0.0);
}

TEST(Kinematics, UnicycleArcIsExact) {
  // A quarter circle of radius 1 m.
  Pose2 p{0, 0, 0};
  const double w = 0.5, v = 0.5, T = (kPi / 2) / w;
  for (int i = 0; i < 1000; ++i) p = IntegrateUnicycle(p, v, w, T / 1000);
  EXPECT_NEAR(p.x_m, 1.0, 1e-9);
  EXPECT_NEAR(p.y_m, 1.0, 1e-9);
  EXPECT_NEAR(p.heading_rad, kPi / 2, 1e-9);
  const Pose2 one = IntegrateUnicycle({0, 0, 0}, v, w, T);
  EXPECT_NEAR(one.x_m, 1.0, 1e-12);
  EXPECT_NEAR(one.y_m, 1.0, 1e-12);
}

TEST(Kinematics, StraightLine) {
  const Pose2 p = IntegrateUnicycle({1, 2, kPi / 2}, 0.4, 0.0, 2.0);
  EXPECT_NEAR(p.x_m, 1.0, 1e-12);
  EXPECT_NEAR(p.y_m, 2.8, 1e-12);
}

}  // namespace
}  // namespace sv
