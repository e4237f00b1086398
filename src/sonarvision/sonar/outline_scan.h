#pragma once
// The recognition paper's ultrasonic outline scan (section 4.1, Figs. 2-3). The sensor, on a
// pan/tilt mount, visits cells of an angular grid in front of the stopped robot: columns are
// pan steps (column 0 straight ahead, positive to the left), rows are tilt steps from the
// bottom row up.
//
// "Scanning starts by measuring the extreme bottom-left point of the object. Afterward, the
// sensor moves upward until it begins to see background, [a reading that exceeds] the first
// measure [by] 20%. In order to find the object once more, the sensor moves horizontally
// towards the object center. This procedure is repeated from the right to the left side."
//
// Here: from the bottom row's centre the sensor pans left until background; the last object
// cell is the bottom-left point and its reading the first measure. It then climbs: up one row
// while the object is there, toward the centre column while it is not; when it passes the
// centre without finding the object, the top is reached. The right side is done the same way
// from the bottom-right point. Each row's object cells lie between its right and left
// outline; the rest is background. That matrix, read top to bottom, gives the 8 features
// (6 row differences, the count of zeros and the count of ones among them).
//
// The scan only reads the outline ("a quick scan"), so only those cells have ranges.
//
// @code
//   OutlineScan s = ScanOutline({}, [&](int col, int row) { return PointAndPing(col, row); });
//   if (!s.wide) classify(s.features);
// @endcode

#include <functional>
#include <vector>

#include "sonarvision/core/geometry.h"

namespace sv {

struct OutlineScanConfig {
  int rows = 7;          ///< 7 rows give the paper's 6 differences
  int half_columns = 8;  ///< columns -8 .. +8
  Angle pan_step = Angle::Degrees(6);
  Angle tilt_step = Angle::Degrees(10);
  Angle bottom_tilt = Angle::Degrees(-20);  ///< the bottom row's tilt
  double background_ratio = 1.2;            ///< background: reading > 1.2 x the first
  void Validate() const;
  int columns() const { return 2 * half_columns + 1; }
  Angle Pan(int col) const { return Angle::Radians(pan_step.radians() * col); }
  Angle Tilt(int row) const {
    return Angle::Radians(bottom_tilt.radians() + tilt_step.radians() * row);
  }
};

struct OutlineScan {
  /// rows x columns, top row first, column index = half_columns - col (left first as seen
  /// from the robot); -1 where the scan took no reading.
  std::vector<std::vector<int>> range_cm;
  std::vector<std::vector<int>> binary;  ///< same layout; 1 object, 0 background
  std::vector<int> features;             ///< the 8 attributes
  int readings = 0;
  /// No background at the bottom row within the grid on some side: a wall or an object wider
  /// than the grid, not a shape to classify.
  bool wide = false;
  /// No echo straight ahead at the bottom row: nothing to scan.
  bool empty = false;
};

/// Runs the scan. `probe(col, row)` points the sensor at that cell and returns the reading in
/// cm (255: no echo).
OutlineScan ScanOutline(const OutlineScanConfig& config,
                        const std::function<int(int col, int row)>& probe);

}  // namespace sv
