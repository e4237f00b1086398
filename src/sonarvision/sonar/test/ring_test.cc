#include "sonarvision/sonar/ring.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sv {
namespace {

TEST(Ring, Pioneer3AtFrontAnglesAreSymmetric) {
  const auto ring = Pioneer3AtFrontRing();
  ASSERT_EQ(ring.size(), 8u);
  const double expected_deg[8] = {90, 50, 30, 10, -10, -30, -50, -90};
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(Angle::Radians(ring[i].heading_rad).degrees(), expected_deg[i], 1e-9);
    EXPECT_NEAR(ring[i].position_m.x, ring[7 - i].position_m.x, 1e-12);
    EXPECT_NEAR(ring[i].position_m.y, -ring[7 - i].position_m.y, 1e-12);
  }
  EXPECT_NEAR(ring[3].position_m.x, 0.245, 1e-12);
}

}  // namespace
}  // namespace sv
