#pragma once
// Processors A and B of the fusion paper (Fig. 4): independent of each other, each turning one
// sensor's data into what processor C fuses.
//
// A (VisionProcessor): a camera frame -> a LandmarkFix. It runs the landmark detector and,
// when both circles are found, places them in the odometry frame (each at the depth its image
// row gives, scaled so that they lie their known spacing apart). On frames where the landmark is
// not detected it can predict where the circles are now by moving the last detection with odometry
// (kPredicted), for at most hold_s seconds and while the landmark is still ahead of the camera. The
// paper names this as its limitation ("if the robot misses the landmark, detecting it again is
// difficult") and as future work; with predict = false, A reports only what the current frame
// shows, as in the paper.
//
// B (SonarProcessor): range readings -> a RangeFix: the paper's min-of-5 no-echo filter per
// transducer; a transducer whose newest reading is older than max_reading_age is invalid.
//
// @code
//   VisionProcessor a({});
//   SonarProcessor b({});
//   b.Add(robot.TakeRanges());
//   RangeFix r = b.Fix(clock.Now());
//   LandmarkFix l = a.Process(frame);  // CameraFrame from a FrameSource
// @endcode

#include <optional>
#include <vector>

#include "sonarvision/fusion/observation.h"
#include "sonarvision/robot/robot.h"
#include "sonarvision/sonar/filter.h"
#include "sonarvision/vision/floor_scan.h"
#include "sonarvision/vision/landmark_detector.h"

namespace sv {

/// Detector settings for the navigation landmark: circles of 0.15 m radius, 1.2 m apart,
/// flanking a door; 600 px minimum puts first detection at about 3.8 m (the paper: 3-4 m).
LandmarkDetectorConfig DoorLandmarkDetectorConfig();

struct VisionProcessorConfig {
  LandmarkDetectorConfig detector = DoorLandmarkDetectorConfig();
  CameraIntrinsics intrinsics{359.36, 160.0, 120.0};  ///< the simulator's camera (48 deg)
  double camera_forward_m = 0.10;                     ///< camera ahead of the robot's centre
  double landmark_spacing_m = 1.2;
  double landmark_radius_m = 0.15;  ///< a lone circle's depth comes from its apparent size
  bool predict = true;
  double hold_s = 10.0;       ///< longest prediction after the last detection
  double min_depth_m = 0.05;  ///< a predicted landmark closer than this is dropped
  /// The visual sonar (vision/floor_scan.h): each frame's floor-boundary points go with the
  /// fix (LandmarkFix::floor) for the safety layer's floor memory. Needs a level camera.
  FloorScanConfig floor_scan;
  double camera_height_m = 0.40;  ///< the simulator's camera
  void Validate() const;
};

class VisionProcessor {
 public:
  explicit VisionProcessor(VisionProcessorConfig config);
  /// Processes one frame (BGR, CV_8UC3) taken at `stamp` with `odometry`.
  LandmarkFix Process(const cv::Mat& bgr, const OdometryReading& odometry, TimePoint stamp);
  LandmarkFix Process(const CameraFrame& frame);
  void Reset() { track_.reset(); }
  int frames() const { return frames_; }
  int detections() const { return detections_; }
  const VisionProcessorConfig& config() const { return config_; }

 private:
  struct Track {
    Vec2 left_odo, right_odo;              // circle centres in the odometry frame
    double left_dz = 0.0, right_dz = 0.0;  // heights above the camera
    TimePoint stamp{};
  };
  VisionProcessorConfig config_;
  LandmarkDetector detector_;
  std::optional<Track> track_;
  int frames_ = 0, detections_ = 0;
};

struct SonarProcessorConfig {
  MinFilterConfig filter;  ///< the paper's five readings
  int transducers = kRingTransducers;
  Duration max_reading_age = std::chrono::milliseconds(1000);
  void Validate() const;
};

class SonarProcessor {
 public:
  explicit SonarProcessor(SonarProcessorConfig config);
  void Add(const RangeReading& r);
  void Add(const std::vector<RangeReading>& readings);
  /// The filtered ranges at `now`.
  RangeFix Fix(TimePoint now) const;
  int rejected() const { return filter_.rejected(); }

 private:
  SonarProcessorConfig config_;
  MinOfNFilter filter_;
  std::vector<std::optional<TimePoint>> last_stamp_;
};

}  // namespace sv
