#include "sonarvision/vision/floor_scan.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "sonarvision/core/error.h"

namespace sv {

void FloorScanConfig::Validate() const {
  for (int c : floor_bgr)
    if (c < 0 || c > 255) throw InputError("floor_scan.floor_bgr: each channel must be 0..255");
  if (!(min_gain > 0 && min_gain <= max_gain))
    throw InputError("floor_scan.min_gain: must be > 0 and <= max_gain");
  if (tolerance < 0) throw InputError("floor_scan.tolerance: must be >= 0");
  if (column_step_px < 1) throw InputError("floor_scan.column_step_px: must be >= 1");
  if (min_run_px < 1) throw InputError("floor_scan.min_run_px: must be >= 1");
  if (!(max_range_m > 0)) throw InputError("floor_scan.max_range_m: must be > 0");
  if (learn_rows_px < 1) throw InputError("floor_scan.learn_rows_px: must be >= 1");
  if (!(chroma_tolerance >= 0)) throw InputError("floor_scan.chroma_tolerance: must be >= 0");
  if (!(min_brightness > 0 && min_brightness <= max_brightness))
    throw InputError("floor_scan.min_brightness: must be > 0 and <= max_brightness");
}

namespace {

// What both paths share: the checks, the rows a foot within max_range_m can be on, the
// floor's colour bounds (whole grey levels, inclusive) and turning feet into points.
struct ScanSetup {
  FloorScan scan;
  double f = 0, cx = 0, cy = 0, fh = 0;
  int top = 0;  // first row searched; rows top..H-1
  bool any_rows = false;
  std::array<int, 3> lo{}, hi{};
};

ScanSetup Setup(const cv::Mat& bgr, const FloorScanConfig& config,
                const CameraIntrinsics& intrinsics, double camera_height_m) {
  config.Validate();
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw InputError("floor_scan: the frame must be a non-empty 8-bit BGR image");
  if (!(camera_height_m > 0)) throw InputError("floor_scan: camera_height_m must be > 0");
  ScanSetup s;
  s.f = intrinsics.focal_px, s.cx = intrinsics.cx, s.cy = intrinsics.cy;
  if (!(s.f > 0)) throw InputError("floor_scan: intrinsics.focal_px must be > 0");
  const int W = bgr.cols, H = bgr.rows;
  s.scan.half_fov_rad = std::atan(std::max(s.cx, W - s.cx) / s.f);
  s.scan.far_depth_m = config.max_range_m;
  // The foot of a thing at depth d meets the floor at image y = cy + h f / d (continuous
  // coordinates, pixel centres at +0.5); the bottom edge of the frame is y = H.
  s.fh = s.f * camera_height_m;
  if (!(H > s.cy + 1)) return s;  // no floor below the horizon in view
  s.any_rows = true;
  s.scan.near_depth_m = s.fh / (H - s.cy);
  s.top = std::clamp(static_cast<int>(std::floor(s.cy + s.fh / config.max_range_m)), 0, H - 1);
  for (std::size_t c = 0; c < 3; ++c) {
    const double ref = config.floor_bgr[c];
    s.lo[c] = std::max(0, static_cast<int>(std::ceil(ref * config.min_gain - config.tolerance)));
    s.hi[c] = std::min(255, static_cast<int>(std::floor(ref * config.max_gain + config.tolerance)));
  }
  return s;
}

// Column u's foot: `is_floor(v)` for rows v = H-1 up to top.
template <typename IsFloor>
void ScanColumn(int u, int H, const FloorScanConfig& config, ScanSetup* s, IsFloor&& is_floor) {
  int run = 0;
  int foot = -1;  // the lowest row of the first non-floor run
  for (int v = H - 1; v >= s->top; --v) {
    if (is_floor(v)) {
      run = 0;
      continue;
    }
    if (++run >= config.min_run_px) {
      foot = v + run - 1;
      break;
    }
  }
  if (foot < 0) return;  // floor all the way to max_range_m
  if (foot == H - 1) {
    ++s->scan.near_columns;  // nearer than the nearest floor in view
    return;
  }
  // The foot lies on the edge between the last floor pixel and the first non-floor one.
  const double y = foot + 1.0;
  const double depth = s->fh / (y - s->cy);
  if (!(depth > 0) || depth > config.max_range_m) return;
  s->scan.points_m.push_back({depth, -(u + 0.5 - s->cx) * depth / s->f});
}

// Every sampled column's foot, `is_floor(u, v)` telling the floor's pixels.
template <typename IsFloor>
void ScanColumns(const cv::Mat& bgr, const FloorScanConfig& config, ScanSetup* s,
                 IsFloor&& is_floor) {
  for (int u = config.column_step_px / 2; u < bgr.cols; u += config.column_step_px)
    ScanColumn(u, bgr.rows, config, s, [&](int v) { return is_floor(u, v); });
}

// The floor as the bottom rows show it: its chromaticity (blue and red shares of B + G + R)
// and its lit brightness; IsFloor tells a pixel of it.
struct LearnedFloor {
  double blue = 0, red = 0;  // shares, medians over the band
  double lo = 0, hi = 0;     // accepted B + G + R
  double tolerance = 0;
  bool IsFloor(const std::uint8_t* p) const {
    const double sum = static_cast<double>(p[0]) + p[1] + p[2];
    if (sum < lo || sum > hi || sum <= 0) return false;
    return std::abs(p[0] / sum - blue) + std::abs(p[2] / sum - red) <= tolerance;
  }
};

double Quantile(std::vector<double>* v, double q) {
  const auto at = v->begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v->size() - 1));
  std::nth_element(v->begin(), at, v->end());
  return *at;
}

LearnedFloor LearnFloor(const cv::Mat& bgr, const FloorScanConfig& config) {
  std::vector<double> blue, red, sum;
  const int W = bgr.cols, H = bgr.rows;
  for (int v = std::max(0, H - config.learn_rows_px); v < H; ++v)
    for (int u = W / 4; u < W - W / 4; u += 2) {
      const std::uint8_t* p = bgr.ptr<std::uint8_t>(v) + 3 * u;
      const double s = static_cast<double>(p[0]) + p[1] + p[2];
      if (s <= 0) continue;
      blue.push_back(p[0] / s);
      red.push_back(p[2] / s);
      sum.push_back(s);
    }
  LearnedFloor f;
  if (sum.empty()) return f;  // lo = hi = 0: nothing is floor
  f.blue = Quantile(&blue, 0.5);
  f.red = Quantile(&red, 0.5);
  const double lit = Quantile(&sum, 0.75);
  f.lo = lit * config.min_brightness;
  f.hi = lit * config.max_brightness;
  f.tolerance = config.chroma_tolerance;
  return f;
}

// LearnedFloor::IsFloor over a band as OpenCV array operations: 255 where floor.
cv::Mat LearnedFloorMask(const cv::Mat& band, const LearnedFloor& f) {
  cv::Mat d;
  band.convertTo(d, CV_64FC3);
  std::vector<cv::Mat> c;
  cv::split(d, c);
  const cv::Mat sum = c[0] + c[1] + c[2];
  cv::Mat blue, red, lit, positive;
  cv::divide(c[0], sum, blue);
  cv::divide(c[2], sum, red);
  const cv::Mat chroma = cv::abs(blue - f.blue) + cv::abs(red - f.red);
  cv::inRange(sum, f.lo, f.hi, lit);
  cv::compare(sum, 0.0, positive, cv::CMP_GT);
  cv::Mat near_hue;
  cv::compare(chroma, f.tolerance, near_hue, cv::CMP_LE);
  return lit & positive & near_hue;
}

}  // namespace

FloorScan ScanFloor(const cv::Mat& bgr, const FloorScanConfig& config,
                    const CameraIntrinsics& intrinsics, double camera_height_m) {
  ScanSetup s = Setup(bgr, config, intrinsics, camera_height_m);
  if (!s.any_rows) return s.scan;
  if (config.learn_floor) {
    const LearnedFloor floor = LearnFloor(bgr, config);
    ScanColumns(bgr, config, &s,
                [&](int u, int v) { return floor.IsFloor(bgr.ptr<std::uint8_t>(v) + 3 * u); });
    return s.scan;
  }
  // Only the sampled columns' pixels are read (a quarter of the band's by default).
  const int lo0 = s.lo[0], lo1 = s.lo[1], lo2 = s.lo[2];
  const int hi0 = s.hi[0], hi1 = s.hi[1], hi2 = s.hi[2];
  ScanColumns(bgr, config, &s, [&](int u, int v) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(v) + 3 * u;
    return p[0] >= lo0 && p[0] <= hi0 && p[1] >= lo1 && p[1] <= hi1 && p[2] >= lo2 && p[2] <= hi2;
  });
  return s.scan;
}

FloorScan ScanFloorReference(const cv::Mat& bgr, const FloorScanConfig& config,
                             const CameraIntrinsics& intrinsics, double camera_height_m) {
  ScanSetup s = Setup(bgr, config, intrinsics, camera_height_m);
  if (!s.any_rows) return s.scan;
  cv::Mat floor;
  if (config.learn_floor) {
    floor = LearnedFloorMask(bgr.rowRange(s.top, bgr.rows), LearnFloor(bgr, config));
  } else {
    cv::inRange(bgr.rowRange(s.top, bgr.rows), cv::Scalar(s.lo[0], s.lo[1], s.lo[2]),
                cv::Scalar(s.hi[0], s.hi[1], s.hi[2]), floor);  // 255 where floor
  }
  ScanColumns(bgr, config, &s,
              [&](int u, int v) { return floor.at<std::uint8_t>(v - s.top, u) != 0; });
  return s.scan;
}

cv::Mat AnnotateFloorScan(const cv::Mat& bgr, const FloorScan& scan,
                          const CameraIntrinsics& intrinsics, double camera_height_m) {
  cv::Mat out = bgr.clone();
  const double f = intrinsics.focal_px, fh = f * camera_height_m;
  if (scan.far_depth_m > 0) {
    const int far_row = static_cast<int>(std::lround(intrinsics.cy + fh / scan.far_depth_m));
    cv::line(out, {0, far_row}, {out.cols - 1, far_row}, cv::Scalar(0, 200, 255), 1);
  }
  for (const Vec2& p : scan.points_m) {
    const cv::Point at(static_cast<int>(std::lround(intrinsics.cx - p.y * f / p.x)),
                       static_cast<int>(std::lround(intrinsics.cy + fh / p.x)));
    cv::circle(out, at, 2, cv::Scalar(0, 0, 255), cv::FILLED);
  }
  return out;
}

}  // namespace sv
