#pragma once
// The simulator's side of run logs: a World as the log's scene (walls, boxes, landmark
// circles; the camera's mount and intrinsics), and the hooks that log a closed-loop run's
// robot 0.

#include "sonarvision/log/run_log.h"
#include "sonarvision/sim/camera.h"
#include "sonarvision/sim/runner.h"
#include "sonarvision/sim/world.h"

namespace sv {

/// The world's walls (a box's own walls left out: the box is drawn whole), boxes and landmark
/// circles, with the default rig and `camera`'s mount and intrinsics.
RunLogScene RunLogSceneFor(const World& world, const CameraConfig& camera = {});

/// Hooks a closed-loop run's options so that robot 0's sonar readings, commands, true pose
/// and odometry (at each control period) go to `log`. `log` and `sim` must outlive the run.
void LogRobotZero(RunOptions* options, RunLog* log, Simulator& sim);

}  // namespace sv
