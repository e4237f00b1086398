#pragma once
// The fusion paper's landmark detector (vision processor A, section 2.2): two blue circles
// found by colour segmentation and connected components, filtered by the paper's rules.
//
// Steps: blue segmentation (HSV thresholds), connected components (8-connected), then the
// rules: a component must lie strictly inside a band of rows around the vanishing point and
// clear of the frame's side columns; its shape ratio (eq. 1: the shorter bounding-box side
// over the longer) must exceed 0.7; its pixel count must lie within [min, max]; its fill
// (pixels over bounding-box area: 0.785 for a disc, 1 for a square) must look like a disc. Among
// the accepted circles the best pair of similar size, roughly level and plausibly spaced is the
// landmark; one accepted circle is a "single"; none is "none". Noise removal is the pixel-count
// floor: specks never pass it.
//
// Two implementations give identical detections (tested): DetectReference(), the plain OpenCV
// composition a user would write (cvtColor to HSV, inRange, connectedComponentsWithStats over
// the whole frame, then the rules), and Detect(), which reads only the band's rows through an
// exact 2^24-entry colour table built from cvtColor itself and labels runs of pixels.
//
// Pixel bounds and band sizes are for 320x240 and scale with the image height.
//
// @code
//   LandmarkDetector det({});
//   LandmarkDetection d = det.Detect(bgr);      // cv::Mat CV_8UC3
//   if (d.found == LandmarkFound::kPair) EstimateLandmarkPose(intrinsics, {}, &d);
// @endcode

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sonarvision/core/geometry.h"

namespace sv {

struct LandmarkDetectorConfig {
  // Blue in OpenCV's 8-bit HSV (H in 0..180).
  int h_min = 100, h_max = 130, s_min = 120, v_min = 60, v_max = 255;
  double vanishing_row = -1.0;  ///< < 0: the image's middle row (a level camera)
  double band_above_px = 100.0;
  double band_below_px = 30.0;
  double min_shape_ratio = 0.7;  ///< eq. (1)
  /// 250 px: a 0.1 m-radius circle at about 4 m through the default 48-deg camera, which puts
  /// first detection where the paper reports it (3-4 m before the landmark).
  int min_pixels = 250;
  int max_pixels = 4000;
  double min_fill = 0.62, max_fill = 0.92;
  // The pair.
  double max_radius_ratio = 1.5;
  double max_dy_over_radius = 0.7;
  double min_spacing_over_radius = 2.0, max_spacing_over_radius = 5.0;
  void Validate() const;
};

struct DetectedCircle {
  Vec2 center_px;  ///< centroid, pixel coordinates (x right, y down, centres at +0.5)
  double radius_px = 0.0;
  int pixels = 0;
  double shape_ratio = 0.0;
  double fill = 0.0;
};

enum class LandmarkFound { kNone, kSingle, kPair };
const char* ToString(LandmarkFound f);

struct LandmarkDetection {
  LandmarkFound found = LandmarkFound::kNone;
  std::vector<DetectedCircle> circles;  ///< accepted: the pair (left first) or the single
  int candidates = 0;                   ///< components that passed every per-circle rule
  int band_top = 0, band_bottom = 0;    ///< rows searched
  // Filled by EstimateLandmarkPose:
  double bearing_rad = 0.0;  ///< to the landmark's centre, positive to the left
  double range_m = -1.0;     ///< rough distance; < 0 when unknown
};

/// Pinhole intrinsics of the camera that took the image.
struct CameraIntrinsics {
  double focal_px = 277.0;
  double cx = 160.0, cy = 120.0;
};

/// The landmark's true size (the paper's landmark: two circles).
struct LandmarkGeometry {
  double radius_m = 0.1;
  double spacing_m = 0.3;
};

/// Component statistics, the common input of the rules (both implementations produce them).
struct ComponentStats {
  int left = 0, top = 0, width = 0, height = 0, pixels = 0;
  double cx = 0.0, cy = 0.0;  ///< centroid in pixel-index coordinates
};

class LandmarkDetector {
 public:
  explicit LandmarkDetector(LandmarkDetectorConfig config);
  ~LandmarkDetector();
  LandmarkDetector(LandmarkDetector&&) noexcept;
  LandmarkDetector& operator=(LandmarkDetector&&) noexcept;

  /// The fast path. `bgr` must be CV_8UC3 and non-empty (throws InputError otherwise).
  LandmarkDetection Detect(const cv::Mat& bgr) const;
  /// The plain OpenCV composition, for comparison and benchmarks.
  LandmarkDetection DetectReference(const cv::Mat& bgr) const;
  /// The rules applied to component statistics of an image of the given size.
  LandmarkDetection ApplyRules(const std::vector<ComponentStats>& components, int rows,
                               int cols) const;
  const LandmarkDetectorConfig& config() const { return config_; }

 private:
  void Band(int rows, int* top, int* bottom) const;
  LandmarkDetectorConfig config_;
  // bit (b | g << 8 | r << 16): inside the HSV thresholds; shared by equal detectors
  std::shared_ptr<const std::vector<std::uint64_t>> lut_;
};

/// Bearing and rough range from the circles' positions and the landmark's true size.
void EstimateLandmarkPose(const CameraIntrinsics& cam, const LandmarkGeometry& geometry,
                          LandmarkDetection* detection);

/// Reads an image file as BGR; InputError naming the file when it is missing or unreadable.
cv::Mat ReadImageBgr(const std::string& path);
/// Draws the band and the accepted circles over a copy of the image (as the paper's Fig. 2b).
cv::Mat AnnotateLandmark(const cv::Mat& bgr, const LandmarkDetection& detection);
/// Writes an image (PNG/JPEG by extension) atomically.
void WriteImage(const std::string& path, const cv::Mat& image);

}  // namespace sv
