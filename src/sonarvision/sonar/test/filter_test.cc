#include "sonarvision/sonar/filter.h"

#include <gtest/gtest.h>

#include <limits>

#include "sonarvision/core/error.h"

namespace sv {
namespace {

TEST(MinOfNFilter, RemovesAnIsolatedDropout) {
  MinOfNFilter f(1, {});
  for (double r : {1.20, 1.21, 5.0, 1.19, 1.20}) f.Add({0, r, r < 5.0, {}});
  ASSERT_TRUE(f.Full(0));
  EXPECT_DOUBLE_EQ(*f.Filtered(0), 1.19);
}

TEST(MinOfNFilter, PassesASingleFalseShortEcho) {
  // The filter's blind spot: one crosstalk reading shorter than the truth is the minimum.
  MinOfNFilter f(1, {});
  for (double r : {1.20, 1.21, 0.35, 1.19, 1.20}) f.Add({0, r, true, {}});
  EXPECT_DOUBLE_EQ(*f.Filtered(0), 0.35);
}

TEST(MinOfNFilter, WindowSlides) {
  MinOfNFilter f(2, {3});
  for (double r : {0.5, 2.0, 2.0, 2.0}) f.Add({1, r, true, {}});
  EXPECT_DOUBLE_EQ(*f.Filtered(1), 2.0);  // 0.5 left the window
  EXPECT_FALSE(f.Filtered(0).has_value());
  EXPECT_FALSE(f.Full(0));
}

TEST(MinOfNFilter, FiveDropoutsInARowStillReadMax) {
  MinOfNFilter f(1, {});
  for (int i = 0; i < 5; ++i) f.Add({0, 5.0, false, {}});
  EXPECT_DOUBLE_EQ(*f.Filtered(0), 5.0);
}

TEST(MinOfNFilter, RejectsHostileReadings) {
  MinOfNFilter f(8, {});
  f.Add({8, 1.0, true, {}});
  f.Add({0, std::numeric_limits<double>::infinity(), true, {}});
  f.Add({0, std::numeric_limits<double>::quiet_NaN(), true, {}});
  EXPECT_EQ(f.rejected(), 3);
  EXPECT_FALSE(f.Filtered(0).has_value());
  EXPECT_FALSE(f.Filtered(-1).has_value());
}

TEST(MinOfNFilter, ValidatesConfig) {
  try {
    MinOfNFilter f(8, {0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "sonar filter: window must be in [1, 1000], got 0");
  }
}

}  // namespace
}  // namespace sv
