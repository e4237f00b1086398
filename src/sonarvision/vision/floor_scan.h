#pragma once
// A "visual sonar" (after Lenser and Veloso's monocular obstacle detection for low-cost
// robots): in each of a set of image columns, the first pixels from the bottom of the frame
// that are not floor mark the foot of whatever stands on the floor there -- a wall, a jamb, a
// pillar. With a level camera at a known height the foot's image row gives its distance
// (depth = height * f / (row - cy)), so a frame yields a range scan across the view, as a
// laser would, for what stands on the floor between the nearest floor the camera sees and
// max_range_m.
//
// The floor is classified by colour: a pixel is floor when each channel lies within
// [ref * min_gain - tolerance, ref * max_gain + tolerance] of the configured floor colour (the
// gains cover the floor's shading with distance; the bounds rounded inward to whole levels). A
// column whose bottom rows are already not floor has something nearer than the nearest visible
// floor (near_depth_m): no point, since its distance is unknown. A wall seen within a few degrees
// of grazing, shaded as dark as the floor, can read as floor: its foot is then placed farther
// along, or not at all.
//
// Inputs: a BGR frame (CV_8UC3) from a level camera (pitch 0). Outputs: points in the camera
// frame (x forward along the optical axis, y left), nearest first per column, left to right.
//
// @code
//   FloorScanConfig cfg;  // the simulator's floor colour by default
//   FloorScan scan = ScanFloor(bgr, cfg, {359.36, 160.0, 120.0}, /*camera_height_m=*/0.40);
//   for (const Vec2& p : scan.points_m) { /* p.x ahead of the camera, p.y to its left */ }
// @endcode

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/vision/landmark_detector.h"

namespace sv {

struct FloorScanConfig {
  bool enabled = true;
  /// The floor's colour (B, G, R): the simulator's default floor (120, 114, 104 RGB).
  std::array<int, 3> floor_bgr{104, 114, 120};
  double min_gain = 0.85;  ///< the floor's darkest shading (far away), as a gain on floor_bgr
  double max_gain = 1.0;
  int tolerance = 8;       ///< grey levels either side of the gained colour (sensor noise)
  int column_step_px = 4;  ///< scan every this many columns (the first at step / 2)
  int min_run_px = 3;      ///< consecutive non-floor pixels that make a foot (noise: fewer)
  double max_range_m = 3.0;
  /// Learn the floor from each frame instead of floor_bgr and the gains: the nearest floor in
  /// view (the bottom learn_rows_px rows of the middle half of the columns) gives the floor's
  /// chromaticity (its median) and brightness (the upper quartile of B + G + R, the lit
  /// floor); a pixel is floor when its chromaticity lies within chroma_tolerance of the
  /// floor's (the sum of the blue and red shares' differences) and its brightness within
  /// [min_brightness, max_brightness] of the floor's. For a camera whose exposure, white
  /// balance and lighting change (a webcam): shadows and vignetting darken the floor without
  /// changing its hue.
  bool learn_floor = false;
  int learn_rows_px = 6;
  double chroma_tolerance = 0.045;
  double min_brightness = 0.45;
  double max_brightness = 1.3;
  /// @throws InputError naming the field.
  void Validate() const;
};

struct FloorScan {
  std::vector<Vec2> points_m;  ///< feet found, camera frame (x forward, y left)
  double near_depth_m = 0.0;   ///< depth of the nearest floor the bottom row shows
  double far_depth_m = 0.0;    ///< the scan's reach (max_range_m)
  double half_fov_rad = 0.0;   ///< half the horizontal view
  int near_columns = 0;        ///< columns with something nearer than near_depth_m
};

/// Scans `bgr` (CV_8UC3, a level camera `camera_height_m` above the floor), reading only the
/// sampled columns' pixels.
/// @throws InputError for an empty or non-BGR frame, a bad config or camera height.
FloorScan ScanFloor(const cv::Mat& bgr, const FloorScanConfig& config,
                    const CameraIntrinsics& intrinsics, double camera_height_m);
/// The same scan as the plain OpenCV composition (cv::inRange over the rows searched, then the
/// columns of the mask): identical results (tested), the baseline of ScanFloor's benchmark.
FloorScan ScanFloorReference(const cv::Mat& bgr, const FloorScanConfig& config,
                             const CameraIntrinsics& intrinsics, double camera_height_m);

/// A copy of `bgr` with each foot drawn where it was found (a red dot on its column and row)
/// and the scan's far row (max_range_m) as a thin line.
cv::Mat AnnotateFloorScan(const cv::Mat& bgr, const FloorScan& scan,
                          const CameraIntrinsics& intrinsics, double camera_height_m);

}  // namespace sv
