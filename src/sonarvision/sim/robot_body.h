#pragma once
// A simulated robot's body and sonar ring: the rectangle its collisions and clearances use,
// placed about its centre of rotation, and the poses of the transducers it fires in turn. The
// default is the Pioneer 3-AT's body and front ring; `RobotBodyFromParams` reads another model
// from an ARIA robot parameter file (docs/robot-params.md).
//
// @code
//   SimConfig c;
//   c.body = RobotBodyFromParams(LoadRobotParams("data/robots/p3dx.p"), "p3dx.p");
//   Simulator sim(LoadWorld("builtin:corridor"), c, 1);  // 511 x 425 mm, 16 sonars
// @endcode

#include <filesystem>
#include <string>
#include <vector>

#include "sonarvision/robot/robot.h"
#include "sonarvision/robot/robot_params.h"
#include "sonarvision/sonar/ring.h"

namespace sv {

/// The body (a rectangle, in the robot's frame: +x forward) and the sonar ring of a simulated
/// robot. The rectangle spans [center_offset_m - length_m / 2, center_offset_m + length_m / 2]
/// along x and +-width_m / 2 across; the centre of rotation is the robot frame's origin.
struct RobotBody {
  double length_m = kP3atLength_m;
  double width_m = kP3atWidth_m;
  double center_offset_m = 0.0;  ///< the rectangle's centre ahead of the centre of rotation
  /// Fired in index order, one after another (ARCOS's numbering: the front ring first).
  std::vector<TransducerPose> transducers = Pioneer3AtFrontRing();

  /// The farthest point of the rectangle from the centre of rotation (m).
  double ReachFromCenter_m() const;
  /// @throws InputError "sim: robot body: ..." on a size outside (0, 5] m, an offset that
  /// leaves the centre of rotation outside the body, or no transducer.
  void Validate() const;
};

/// The body of a parameter file: RobotLength x RobotWidth, placed by RobotLengthFront and
/// RobotLengthRear (0: half the length), and every SonarUnit. `file` (the name the user gave)
/// starts each error.
/// @throws InputError "FILE: KEY: what is wrong" for a file the simulator cannot model: no
/// sonar, a size beyond 5 m, front and rear lengths that do not add up to the length (to
/// 1 mm), a transducer more than 0.1 m outside the body.
RobotBody RobotBodyFromParams(const RobotParams& params, const std::string& file);
/// LoadRobotParams then RobotBodyFromParams, errors naming the path as given.
RobotBody LoadRobotBody(const std::filesystem::path& file);

}  // namespace sv
