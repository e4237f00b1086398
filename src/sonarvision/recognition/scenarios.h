#pragma once
// The recognition paper's three sensing scenarios (section 4), as state machines on the NXT
// interface (robot/nxt.h), so the same code drives the simulator and a real robot.
//
//  - Ru (ultrasonic): a random trajectory; stop when the sensor reads 20 cm or less; scan the
//    object's outline (sonar/outline_scan.h); 8 features. A scan that finds no side edge is a
//    wall: the robot backs off, turns away and wanders on.
//  - Rc (camera): a random trajectory until the Haar cascade detects an object; steer to keep
//    the detection centred; stop when the object has been detected in more than 5 consecutive
//    frames (RcStop::kFrames; RcStop::kHits stops at a number of raw hits in one frame); take
//    the picture; 13 features (vision/shape_pipeline.h).
//  - Ruc (both): the camera keeps the object centred while approaching, with the same cascade
//    as Rc (RucTracker::kCascade; RucTracker::kBlob tracks the shape pipeline's largest blob of
//    the 16x12 cells instead); the ultrasonic sensor stops the robot at 20 cm; take the
//    picture; 13 features.
//
// @code
//   Rng rng(7);
//   Acquisition a = RunScenario(Scenario::kRu, robot, ScenarioConfig{}, rng);
//   if (a.acquired) classify(a.features);
// @endcode

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sonarvision/core/rng.h"
#include "sonarvision/robot/nxt.h"
#include "sonarvision/sonar/outline_scan.h"
#include "sonarvision/vision/shape_pipeline.h"

namespace cv {
class CascadeClassifier;
}

namespace sv {

enum class Scenario { kRu, kRc, kRuc };
const char* ToString(Scenario s);              ///< "ru", "rc", "ruc"
Scenario ParseScenario(const std::string& s);  ///< throws InputError naming --scenario

/// Rc's stop rule.
enum class RcStop {
  kFrames,  ///< the tracked object detected in rc_min_frames consecutive frames (default)
  kHits,    ///< the tracked detection holding rc_min_detections raw hits in one frame
};
const char* ToString(RcStop r);            ///< "frames", "hits"
RcStop ParseRcStop(const std::string& s);  ///< throws InputError naming --rc-stop

/// Ruc's tracker.
enum class RucTracker {
  kCascade,  ///< the largest detection of Rc's Haar cascade (default)
  kBlob,     ///< the shape pipeline's largest blob (TrackBlob)
};
const char* ToString(RucTracker t);                ///< "cascade", "blob"
RucTracker ParseRucTracker(const std::string& s);  ///< throws InputError naming --ruc-track

struct ScenarioConfig {
  double cruise_mps = 0.12;
  double approach_mps = 0.08;              ///< while tracking
  int stop_cm = 20;                        ///< the paper's stopping distance
  Angle drive_tilt = Angle::Degrees(-10);  ///< the sensor's tilt while driving
  Duration period = std::chrono::milliseconds(50);
  double max_time_s = 240.0;
  double wander_min_s = 2.0, wander_max_s = 6.0;  ///< straight legs of the random trajectory
  OutlineScanConfig scan;
  ShapePipelineConfig pipeline;
  double track_gain_radps = 1.2;  ///< turn per unit of horizontal image offset (-1..1)
  int min_contrast = 40;          ///< grey levels between the clusters for a tracked blob
  RcStop rc_stop = RcStop::kFrames;
  int rc_min_frames = 6;       ///< kFrames: "more than 5" frames in a row with a detection
  int rc_min_detections = 60;  ///< kHits: raw hits on the tracked object in one frame
  double rc_scale_factor = 1.1;
  RucTracker ruc_tracker = RucTracker::kCascade;
  void Validate() const;
};

/// Whether scenario `s` with config `c` needs the Haar cascade (Rc always; Ruc with kCascade).
bool NeedsCascade(Scenario s, const ScenarioConfig& c);

struct Acquisition {
  Scenario scenario = Scenario::kRu;
  bool acquired = false;
  std::vector<int> features;  ///< 8 (ultrasonic) or 13 (image)
  OutlineScan scan;           ///< Ru
  cv::Mat frame;              ///< Rc, Ruc: the picture taken (BGR)
  ShapeStages stages;         ///< Rc, Ruc: the pipeline's stages of that picture
  int stop_reading_cm = -1;   ///< the reading that stopped the robot (Ru, Ruc)
  int rc_detections = 0;      ///< Rc: raw detections in the picture's frame
  int rc_frames = 0;          ///< Rc: consecutive frames with a detection at the stop
  int walls_rejected = 0;     ///< Ru: stops whose scan found a wall
  int bumps = 0;              ///< times the robot backed off after touching something
  int frames = 0;             ///< camera frames processed
  double time_s = 0.0;
  std::string failure;  ///< why nothing was acquired ("timeout")
};

/// The object a frame shows, from the shape pipeline's cells: the largest 8-connected blob.
struct TrackedBlob {
  bool seen = false;
  double x = 0.0;  ///< horizontal centre, -1 (left edge) .. 1 (right edge)
  int cells = 0;
};
TrackedBlob TrackBlob(const FastShapePipeline& pipe, const cv::Mat& bgr, int min_contrast);

/// Runs one scenario until a representation is acquired or max_time_s passes. Rc, and Ruc
/// with the cascade tracker, need the cascade (throws InputError without one).
Acquisition RunScenario(Scenario s, NxtInterface& robot, const ScenarioConfig& config, Rng& rng,
                        cv::CascadeClassifier* cascade = nullptr);

/// A CameraFrame's image as a cv::Mat (a copy).
cv::Mat ToMat(const ImageBgr& image);

}  // namespace sv
