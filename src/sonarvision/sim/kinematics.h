#pragma once
// Pioneer 3-AT motion: skid steer modelled as a unicycle with velocity and acceleration limits
// (defaults: MobileSim's p3at model, docs/arcos.md section 7).

#include "sonarvision/core/geometry.h"
#include "sonarvision/robot/robot.h"

namespace sv {

struct DriveLimits {
  double max_forward_mps = 0.6;     ///< MobileSim p3at max_speed
  double max_turn_radps = 0.75;     ///< MobileSim p3at (about 43 deg/s)
  double accel_mps2 = 0.3;          ///< translational acceleration
  double decel_mps2 = 0.6;          ///< translational deceleration
  double turn_accel_radps2 = 1.74;  ///< rotational acceleration and deceleration
  void Validate() const;
};

/// Current wheel-level state: the velocities actually achieved.
struct DriveState {
  double forward_mps = 0.0;
  double turn_radps = 0.0;
};

/// Moves `state` toward `cmd` for dt seconds under `limits` (clamped speeds, bounded
/// acceleration; decelerating uses the deceleration limit).
DriveState StepDrive(const DriveState& state, const DriveCommand& cmd, const DriveLimits& limits,
                     double dt_s);

/// Exact unicycle integration: the pose after moving at (v, w) for dt seconds.
Pose2 IntegrateUnicycle(const Pose2& pose, double forward_mps, double turn_radps, double dt_s);

/// The same, given cos/sin of the start heading, also returning cos/sin of the end heading
/// (for callers that step many times from one pose; one sincos per call).
Pose2 IntegrateUnicycle(const Pose2& pose, double cos0, double sin0, double forward_mps,
                        double turn_radps, double dt_s, double* cos1, double* sin1);

}  // namespace sv
