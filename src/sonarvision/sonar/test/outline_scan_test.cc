#include "sonarvision/sonar/outline_scan.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

// A silhouette on the grid: `inside(col, row)` reads 22 cm, anything else the far wall.
OutlineScan Scan(const std::function<bool(int, int)>& inside, int* probes = nullptr) {
  const OutlineScan s =
      ScanOutline({}, [&](int col, int row) { return inside(col, row) ? 22 : 140; });
  if (probes) *probes = s.readings;
  return s;
}

TEST(OutlineScan, RectangleGivesEqualRows) {
  // Columns -3..3, rows 0..4.
  const OutlineScan s = Scan([](int c, int r) { return std::abs(c) <= 3 && r <= 4; });
  ASSERT_EQ(s.binary.size(), 7u);
  // Top to bottom: two empty rows, then five of width 7.
  for (int r = 0; r < 7; ++r) {
    int ones = 0;
    for (int v : s.binary[static_cast<std::size_t>(r)]) ones += v;
    EXPECT_EQ(ones, r < 2 ? 0 : 7) << r;
  }
  EXPECT_EQ(s.features, (std::vector<int>{0, 7, 0, 0, 0, 0, 5, 0}));
  EXPECT_FALSE(s.wide);
  EXPECT_LT(s.readings, 7 * 17);  // an outline scan, not the whole grid
}

TEST(OutlineScan, TriangleNarrowsUpward) {
  // Half width 5 at the bottom, one column less per row.
  const OutlineScan s = Scan([](int c, int r) { return std::abs(c) <= 5 - r; });
  std::vector<int> widths;
  for (const auto& row : s.binary) {
    int ones = 0;
    for (int v : row) ones += v;
    widths.push_back(ones);
  }
  EXPECT_EQ(widths, (std::vector<int>{0, 1, 3, 5, 7, 9, 11}));
  EXPECT_EQ(s.features, (std::vector<int>{1, 2, 2, 2, 2, 2, 0, 1}));
}

TEST(OutlineScan, WallsAndEmptyViewsAreFlagged) {
  EXPECT_TRUE(Scan([](int, int) { return true; }).wide);
  const OutlineScan none = ScanOutline({}, [](int, int) { return 255; });
  EXPECT_TRUE(none.empty);
  EXPECT_EQ(none.readings, 1);
  OutlineScanConfig bad;
  bad.background_ratio = 1.0;
  EXPECT_THROW_WITH(ScanOutline(bad, [](int, int) { return 20; }), InputError,
                    "background_ratio must be > 1");
}

TEST(OutlineScan, TheFirstMeasureSetsTheBackgroundLevel) {
  // The object's readings grow toward its left edge (seen obliquely): 20 cm at the centre,
  // 23 at column 3; a reading of 27 is background for a first measure of 22 (27 > 26.4) but
  // would not be for 23 (27.6).
  const OutlineScan s = ScanOutline({}, [](int c, int r) {
    if (std::abs(c) > 3 || r > 2) return 140;
    return 20 + std::abs(c);
  });
  EXPECT_FALSE(s.wide);
  int ones = 0;
  for (int v : s.binary.back()) ones += v;
  EXPECT_EQ(ones, 7);
}

}  // namespace
}  // namespace sv
