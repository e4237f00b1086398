#include "sonarvision/robot/robot.h"

#include <gtest/gtest.h>

#include <limits>

namespace sv {
namespace {

TEST(LatestRanges, KeepsNewestPerTransducerAndRejectsHostile) {
  LatestRanges l(8);
  l.Add({2, 1.0, true, {}});
  l.Add({2, 1.5, true, {}});
  l.Add({9, 1.0, true, {}});
  l.Add({-1, 1.0, true, {}});
  l.Add({3, std::numeric_limits<double>::quiet_NaN(), true, {}});
  ASSERT_TRUE(l.latest()[2].has_value());
  EXPECT_DOUBLE_EQ(l.latest()[2]->range_m, 1.5);
  EXPECT_FALSE(l.latest()[3].has_value());
  EXPECT_EQ(l.rejected(), 3);
}

}  // namespace
}  // namespace sv
