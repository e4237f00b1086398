#include "sonarvision/core/time.h"

#include <gtest/gtest.h>

namespace sv {
namespace {

TEST(Time, SimulatedClockAdvancesOnlyWhenTold) {
  SimulatedClock c;
  EXPECT_EQ(ToSeconds(c.Now()), 0.0);
  c.Advance(std::chrono::milliseconds(250));
  EXPECT_DOUBLE_EQ(ToSeconds(c.Now()), 0.25);
  c.Set(TimePoint(std::chrono::seconds(3)));
  EXPECT_DOUBLE_EQ(ToSeconds(c.Now()), 3.0);
}

TEST(Time, SecondsRoundTrip) {
  EXPECT_EQ(FromSeconds(0.04), std::chrono::milliseconds(40));
  EXPECT_DOUBLE_EQ(ToSeconds(std::chrono::microseconds(1500)), 0.0015);
}

TEST(Time, WallClockIsMonotonic) {
  WallClock w;
  const auto a = w.Now();
  const auto b = w.Now();
  EXPECT_LE(a, b);
}

}  // namespace
}  // namespace sv
