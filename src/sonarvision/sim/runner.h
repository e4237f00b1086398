#pragma once
// Closed-loop runs: controllers drive simulated robots in virtual time (exactly reproducible)
// or paced against the wall clock (real time).

#include <functional>
#include <string>
#include <vector>

#include "sonarvision/robot/robot.h"
#include "sonarvision/sim/simulator.h"

namespace sv {

struct RunOptions {
  Duration duration = std::chrono::seconds(60);
  Duration control_period = std::chrono::milliseconds(100);  ///< ARIA's 100 ms cycle
  Duration trace_period = std::chrono::milliseconds(100);
  /// Real time: sleep so that virtual time keeps pace with `wall` (must then be set).
  bool realtime = false;
  const Clock* wall = nullptr;
  /// Called about every simulated second with (sim_s, total_s).
  std::function<void(double, double)> progress;
  /// Called after every simulation step (e.g. to render camera frames at their own rate).
  std::function<void(const Simulator&)> on_step;
  /// Called with every range reading (robot index, reading) and every command sent.
  std::function<void(int, const RangeReading&)> on_range;
  std::function<void(int, const DriveCommand&)> on_command;
  /// Stop early when this returns true (checked every control period).
  std::function<bool(const Simulator&)> stop;
  void Validate() const;
};

/// One trace sample: the true pose and the latest reading of each transducer.
struct TraceSample {
  double t_s = 0.0;
  Pose2 pose;
  std::vector<double> ranges_m;
  std::vector<bool> echoes;
};

struct RobotRunResult {
  std::string name;
  std::vector<TraceSample> trace;
  double distance_m = 0.0;
  int collisions = 0;
  double min_clearance_m = 0.0;
};

struct RunResult {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t rays = 0;
  std::vector<RobotRunResult> robots;
};

/// Runs `controllers[i]` on robot i of `sim` (null entries leave a robot idle).
RunResult RunClosedLoop(Simulator& sim, const std::vector<Controller*>& controllers,
                        const RunOptions& options);

}  // namespace sv
