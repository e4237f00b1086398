#pragma once
// The controller factory: the steering policy by name (the rule-based teacher, or a network
// variant loaded from its model file), processors A, B and C built from a controller profile
// for a camera, and the real-time runner that gives each its thread. The simulator's runs,
// `robot run`, `nav soak` and the ROS node all build their controller here.
//
// @code
//   const ControllerProfile profile = ResolveProfile("paper", {});
//   const NavController ctl = MakeNavController("fusion", "", profile);
//   auto policy = ctl.make();
//   ControllerParts parts(profile, ctl.name, CameraGeometry{}, *policy);
//   RangeFix fix = parts.b.Fix(now);  // then parts.c.Step(fix, landmark, now)
//
//   RealtimeController live(ctl, profile, CameraGeometry{}, {clock, frames, ranges, drive});
//   live.runner().Start();  // A, B and C on their own threads until Stop()
// @endcode

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/fusion/processors.h"
#include "sonarvision/fusion/profile.h"
#include "sonarvision/fusion/realtime.h"

namespace sv {

/// A controller by name: "teacher" (the profile's teacher rules), or a network variant
/// ("fusion", "sonar-only", "vision-only") loaded from a model file. make() gives each thread
/// its own policy.
struct NavController {
  std::string name;
  std::function<std::unique_ptr<SteeringPolicy>()> make;
  /// The path of the model file (empty for the teacher) and the profile it was trained with
  /// (none for the teacher, or a model file that records none).
  std::filesystem::path model;
  std::optional<ControllerProfile> trained_with;
};
/// @throws InputError for an unknown name, a missing or bad model file, or a model of another
/// variant.
NavController MakeNavController(const std::string& name, const std::filesystem::path& model,
                                const ControllerProfile& profile = {});
/// The model file a variant uses by default: DataDir()/models/nav-VARIANT.json.
std::filesystem::path DefaultNavModelPath(const std::string& variant);
/// C's configuration for a controller: the camera-only variant gets no sonar, the sonar-only
/// one no camera.
FusionConfig FusionConfigFor(const std::string& controller, FusionConfig base);
/// One line per field that changes the network's inputs and differs between the model's
/// training profile and `profile` ("vision.predict: the model was trained with true, this run
/// has false"); empty for the teacher or a model that records no profile.
std::vector<std::string> InputProfileMismatches(const NavController& controller,
                                                const ControllerProfile& profile);

/// The simulator's camera: 320 x 240 px with a 48 deg horizontal view.
CameraIntrinsics SimulatorCameraIntrinsics();

/// What processor A needs to know of the camera: its pinhole intrinsics (px) and where it sits
/// on the robot (m, rad). The defaults are the simulator's camera and mount.
struct CameraGeometry {
  CameraIntrinsics intrinsics = SimulatorCameraIntrinsics();
  double forward_m = 0.10;  ///< ahead of the robot's centre
  double height_m = 0.40;   ///< above the floor
  double pitch_rad = 0.0;   ///< 0: level (the visual sonar needs a level camera)
};
/// `vision` placed on `camera`: its intrinsics and position, and the visual sonar off for a
/// camera that is not level.
VisionProcessorConfig VisionConfigForCamera(VisionProcessorConfig vision,
                                            const CameraGeometry& camera);

/// Processors A, B and C of one controller, built from a profile. `policy` must outlive them.
struct ControllerParts {
  ControllerParts(const ControllerProfile& profile, const std::string& controller,
                  const CameraGeometry& camera, SteeringPolicy& policy);
  VisionProcessor a;
  SonarProcessor b;
  FusionProcessor c;
};

/// What a real-time controller reads and drives: the clock its periods are in, the camera, the
/// sonar and the motors. Each must be safe to call from the thread that uses it.
struct RealtimeLinks {
  const Clock& clock;
  FrameSource& frames;
  RangeSource& ranges;
  DriveSink& drive;
};

/// A whole controller ready to run in real time: its own policy, processors A, B and C from
/// the profile, and the runner that gives each a thread (not started).
class RealtimeController {
 public:
  RealtimeController(const NavController& controller, const ControllerProfile& profile,
                     const CameraGeometry& camera, const RealtimeLinks& links,
                     const RealtimeConfig& config = {});
  /// With a policy the caller owns (it must outlive the controller).
  RealtimeController(SteeringPolicy& policy, const ControllerProfile& profile,
                     const CameraGeometry& camera, const RealtimeLinks& links,
                     const RealtimeConfig& config = {});
  RealtimeFusion& runner() { return runner_; }
  const RealtimeFusion& runner() const { return runner_; }
  const ControllerParts& parts() const { return parts_; }

 private:
  std::unique_ptr<SteeringPolicy> owned_;  ///< null when the caller owns the policy
  ControllerParts parts_;
  RealtimeFusion runner_;
};

}  // namespace sv
