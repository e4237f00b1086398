#include "sonarvision/fusion/observation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sonarvision/core/error.h"

namespace sv {
namespace {

TEST(Observation, RangesAreNormalisedAndMissingOnesReadAsNothingSeen) {
  RangeFix r;
  for (int i = 0; i < kRingTransducers; ++i) {
    r.range_m[static_cast<std::size_t>(i)] = 0.5 * (i + 1);
    r.valid[static_cast<std::size_t>(i)] = i != 3;
  }
  r.range_m[7] = std::numeric_limits<double>::quiet_NaN();
  const Observation o = Encode(&r, nullptr, {});
  EXPECT_DOUBLE_EQ(o[0], 0.1);
  EXPECT_DOUBLE_EQ(o[2], 0.3);
  EXPECT_DOUBLE_EQ(o[3], 1.0);  // invalid
  EXPECT_DOUBLE_EQ(o[7], 1.0);  // NaN
  const Observation none = Encode(nullptr, nullptr, {});
  for (int i = 0; i < kRingTransducers; ++i)
    EXPECT_DOUBLE_EQ(none[static_cast<std::size_t>(i)], 1.0);
}

TEST(Observation, LandmarkSeenOrTheNotSeenCode) {
  LandmarkFix l;
  l.source = LandmarkSource::kDetected;
  l.left_uv = {-0.3, -0.1};
  l.right_uv = {5.0, -0.1};  // clamped to max_abs_uv
  Observation o = Encode(nullptr, &l, {});
  EXPECT_DOUBLE_EQ(o[8], -0.3);
  EXPECT_DOUBLE_EQ(o[9], -0.1);
  EXPECT_DOUBLE_EQ(o[10], 2.0);
  EXPECT_FALSE(LandmarkUnseen(o));
  l.source = LandmarkSource::kNone;
  o = Encode(nullptr, &l, {});
  EXPECT_TRUE(LandmarkUnseen(o));
  EXPECT_DOUBLE_EQ(o[8], 0.0);
  EXPECT_DOUBLE_EQ(o[9], 1.0);
  EXPECT_TRUE(LandmarkUnseen(Encode(nullptr, nullptr, {})));
}

TEST(Observation, HistoryShiftsNewestFirstAndFillsAtStart) {
  InputHistory h;
  Observation a{}, b{}, c{};
  a.fill(1.0);
  b.fill(2.0);
  c.fill(3.0);
  h.Push(a);
  for (int k = 0; k < kFusionInputs; ++k)
    EXPECT_DOUBLE_EQ(h.inputs()[static_cast<std::size_t>(k)], 1.0);
  h.Push(b);
  h.Push(c);
  EXPECT_DOUBLE_EQ(h.inputs()[0], 3.0);
  EXPECT_DOUBLE_EQ(h.inputs()[12], 2.0);
  EXPECT_DOUBLE_EQ(h.inputs()[24], 1.0);
  EXPECT_EQ(h.count(), 3);
}

TEST(Observation, VariantsReadTheirPartOfTheInputs) {
  EXPECT_EQ(InputSubset("fusion").size(), 36u);
  EXPECT_EQ(InputSubset("sonar-only").size(), 24u);
  EXPECT_EQ(InputSubset("vision-only").size(), 12u);
  EXPECT_EQ(InputSubset("vision-only").front(), 8);
  const auto names = FusionInputNames();
  ASSERT_EQ(names.size(), 36u);
  EXPECT_EQ(names[0], "r0_t");
  EXPECT_EQ(names[11], "vr_t");
  EXPECT_EQ(names[35], "vr_t2");
  try {
    InputSubset("lidar");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller 'lidar'"), std::string::npos);
  }
}

}  // namespace
}  // namespace sv
