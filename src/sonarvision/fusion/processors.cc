#include "sonarvision/fusion/processors.h"

#include <algorithm>
#include <cmath>

#include "sonarvision/core/error.h"

namespace sv {

LandmarkDetectorConfig DoorLandmarkDetectorConfig() {
  LandmarkDetectorConfig c;
  c.min_pixels = 600;
  c.max_pixels = 12000;
  c.min_spacing_over_radius = 3.0;
  c.max_spacing_over_radius = 10.0;
  return c;
}

void VisionProcessorConfig::Validate() const {
  detector.Validate();
  if (!(intrinsics.focal_px > 0)) throw InputError("vision: intrinsics.focal_px: must be > 0");
  if (!(landmark_spacing_m > 0)) throw InputError("vision: landmark_spacing_m: must be > 0");
  if (!(landmark_radius_m > 0)) throw InputError("vision: landmark_radius_m: must be > 0");
  if (!(hold_s >= 0)) throw InputError("vision: hold_s: must be >= 0");
  if (!(min_depth_m > 0)) throw InputError("vision: min_depth_m: must be > 0");
  floor_scan.Validate();
  if (!(camera_height_m > 0)) throw InputError("vision: camera_height_m: must be > 0");
}

VisionProcessor::VisionProcessor(VisionProcessorConfig config)
    : config_(config), detector_((config.Validate(), config.detector)) {}

LandmarkFix VisionProcessor::Process(const CameraFrame& frame) {
  if (frame.image.empty()) throw InputError("vision: empty camera frame");
  const cv::Mat m(frame.image.height, frame.image.width, CV_8UC3,
                  const_cast<std::uint8_t*>(frame.image.data.data()));
  return Process(m, frame.odometry, frame.stamp);
}

namespace {

// The landmark's mean depth from the circles' image positions l, r (normalised: u right, v
// down), for a level camera and two circles at one height: circle i lies at depth k / |v_i|
// and lateral -u_i k / |v_i|, and k (the circles' height above the camera) is the one that
// puts them `spacing` apart on the floor plan. `square`, spacing / image distance, is right
// only for a wall square to the camera; seen at an angle the circles are nearer each other in
// the image and it reads the wall too far (8-25 cm at 0.3-0.4 rad from 2.4-3 m; unit test
// VisionProcessorTest.DepthOfAWallSeenAtAnAngle). It is kept when the rows
// cannot tell the depths apart (circles at the camera's height, or above and below it) or
// disagree with it by more than a wall seen from the side could explain.
double WallDepth(Vec2 l, Vec2 r, double spacing, double square) {
  if (!(l.y * r.y > 0) || std::min(std::abs(l.y), std::abs(r.y)) < 1e-3) return square;
  const double al = 1.0 / std::abs(l.y), ar = 1.0 / std::abs(r.y);
  const double apart = std::hypot(al - ar, r.x * ar - l.x * al);
  if (!(apart > 1e-9)) return square;
  const double k = spacing / apart;
  const double depth = 0.5 * k * (al + ar);
  if (!std::isfinite(depth) || depth > 1.1 * square || depth < 0.6 * square) return square;
  return depth;
}

}  // namespace

LandmarkFix VisionProcessor::Process(const cv::Mat& bgr, const OdometryReading& odo,
                                     TimePoint stamp) {
  ++frames_;
  const LandmarkDetection d = detector_.Detect(bgr);
  const CameraIntrinsics& k = config_.intrinsics;
  // Scale the intrinsics when the frame is not the size they were given for.
  const double scale = bgr.cols / (2.0 * k.cx);
  const double f = k.focal_px * scale, cx = k.cx * scale, cy = k.cy * scale;
  const Vec2 cam_at = odo.pose.Transform({config_.camera_forward_m, 0.0});
  const Pose2 cam{cam_at.x, cam_at.y, odo.pose.heading_rad};
  LandmarkFix fix;
  fix.stamp = stamp;
  fix.odometry_pose = odo.pose;
  if (config_.floor_scan.enabled) {
    const FloorScan scan = ScanFloor(bgr, config_.floor_scan, {f, cx, cy}, config_.camera_height_m);
    FloorView& fv = fix.floor;
    fv.scanned = true;
    fv.camera_x_m = config_.camera_forward_m;
    fv.near_depth_m = scan.near_depth_m;
    fv.far_depth_m = scan.far_depth_m;
    fv.half_fov_rad = scan.half_fov_rad;
    fv.points_m.reserve(scan.points_m.size());
    for (const Vec2& p : scan.points_m) fv.points_m.push_back({p.x + fv.camera_x_m, p.y});
  }
  fix.single_circle = d.found == LandmarkFound::kSingle;
  if (fix.single_circle && !d.circles.empty() && d.circles[0].radius_px > 0) {
    const DetectedCircle& c = d.circles[0];
    fix.lone_uv = {(c.center_px.x - cx) / f, (c.center_px.y - cy) / f};
    fix.lone_depth_m = config_.landmark_radius_m * f / c.radius_px;
  }
  if (d.found == LandmarkFound::kPair) {
    ++detections_;
    const Vec2 l{(d.circles[0].center_px.x - cx) / f, (d.circles[0].center_px.y - cy) / f};
    const Vec2 r{(d.circles[1].center_px.x - cx) / f, (d.circles[1].center_px.y - cy) / f};
    const double du = std::hypot(r.x - l.x, r.y - l.y);
    if (du > 1e-6) {
      const double depth =
          WallDepth(l, r, config_.landmark_spacing_m, config_.landmark_spacing_m / du);
      fix.source = LandmarkSource::kDetected;
      fix.left_uv = l;
      fix.right_uv = r;
      fix.depth_m = depth;
      fix.range_m = depth * std::hypot(1.0, 0.5 * (l.x + r.x));
      // Camera frame: x ahead, y left; u is right-positive, v down-positive. The track keeps
      // each circle at its own depth, as the door guard reads a fix. At one shared depth it
      // would hold the door's wall square to the camera, and a wall seen at an angle would
      // turn as the robot drives on.
      const auto [xl, xr] = fix.CircleDepthsM();
      track_ = Track{cam.Transform({xl, -l.x * xl}), cam.Transform({xr, -r.x * xr}), -l.y * xl,
                     -r.y * xr, stamp};
      return fix;
    }
  }
  if (config_.predict && track_ && ToSeconds(stamp - track_->stamp) <= config_.hold_s &&
      stamp >= track_->stamp) {
    const Vec2 lc = cam.InverseTransform(track_->left_odo);
    const Vec2 rc = cam.InverseTransform(track_->right_odo);
    const double depth = 0.5 * (lc.x + rc.x);
    if (lc.x > config_.min_depth_m && rc.x > config_.min_depth_m) {
      fix.source = LandmarkSource::kPredicted;
      fix.left_uv = {-lc.y / lc.x, -track_->left_dz / lc.x};
      fix.right_uv = {-rc.y / rc.x, -track_->right_dz / rc.x};
      fix.depth_m = depth;
      fix.range_m = ((lc + rc) * 0.5).Norm();
      return fix;
    }
    track_.reset();
  }
  return fix;
}

void SonarProcessorConfig::Validate() const {
  filter.Validate();
  if (transducers < 1 || transducers > 64) throw InputError("sonar: transducers: 1..64");
  if (max_reading_age <= Duration::zero()) throw InputError("sonar: max_reading_age: must be > 0");
}

SonarProcessor::SonarProcessor(SonarProcessorConfig config)
    : config_((config.Validate(), config)),
      filter_(config.transducers, config.filter),
      last_stamp_(static_cast<std::size_t>(config.transducers)) {}

void SonarProcessor::Add(const RangeReading& r) {
  const int before = filter_.rejected();
  filter_.Add(r);
  if (filter_.rejected() == before) last_stamp_[static_cast<std::size_t>(r.transducer)] = r.stamp;
}

void SonarProcessor::Add(const std::vector<RangeReading>& readings) {
  for (const RangeReading& r : readings) Add(r);
}

RangeFix SonarProcessor::Fix(TimePoint now) const {
  RangeFix fix;
  const int n = std::min(config_.transducers, kRingTransducers);
  for (int i = 0; i < n; ++i) {
    const auto& s = last_stamp_[static_cast<std::size_t>(i)];
    const auto v = filter_.Filtered(i);
    if (!s || !v) continue;
    if (*s > fix.stamp) fix.stamp = *s;
    if (now - *s > config_.max_reading_age) continue;
    fix.range_m[static_cast<std::size_t>(i)] = *v;
    fix.valid[static_cast<std::size_t>(i)] = true;
  }
  return fix;
}

}  // namespace sv
