#pragma once
// A simulated robot that runs in real time behind the same interfaces as a Pioneer on a serial
// line: a simulator thread steps the world to keep pace with a wall clock running `time_scale`
// times faster than real time, renders robot 0's camera at the camera's rate (with the image
// noise and the faults of the navigation runs), and hands sonar readings, frames, odometry and
// drive commands across under one mutex (the robot's "hardware link"). The real-time
// processors, `RunNavigationRealtime` and the ROS node drive it as they would drive hardware.
// Not reproducible run to run (thread timing), by design; for that use RunNavigation.
//
// @code
//   SimulatedRobot robot(LoadNavWorld("builtin:door"), {});
//   robot.Start();
//   robot.Drive({0.3, 0.0});
//   ...                          // robot.TakeRanges(), robot.TakeFrame(), robot.Odometry()
//   robot.Stop();                // joins the simulator thread
//   robot.truth().collisions;
// @endcode

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "sonarvision/nav/nav_run.h"

namespace sv {

/// Wall time since construction, times `scale` (the clock of a simulator run in real time).
class ScaledWallClock final : public Clock {
 public:
  explicit ScaledWallClock(double scale) : scale_(scale) {}
  TimePoint Now() const override;

 private:
  WallClock wall_;
  double scale_;
};

struct SimulatedRobotConfig {
  NavRunConfig run;         ///< sensors, camera, faults and seed of the navigation runs
  double time_scale = 1.0;  ///< robot seconds per wall second, (0, 1000]
  double end_s = 0.0;       ///< stop stepping at this robot time (0: run until Stop())
  bool camera = true;       ///< render robot 0's camera
  void Validate() const;
};

class SimulatedRobot final : public RobotInterface, public FrameSource {
 public:
  SimulatedRobot(World world, SimulatedRobotConfig config);
  ~SimulatedRobot() override;
  SimulatedRobot(const SimulatedRobot&) = delete;
  SimulatedRobot& operator=(const SimulatedRobot&) = delete;

  /// Starts the simulator thread and the robot's clock (once). Start it before anything that
  /// reads clock() runs (the clock restarts at zero here).
  void Start();
  /// Stops and joins the simulator thread (idempotent).
  void Stop();
  /// True once the robot's time reached `end_s`.
  bool finished() const { return finished_.load(); }
  /// Blocks until finished() or until `wall` has passed; returns finished().
  bool WaitFinished(Duration wall);

  /// The scaled wall clock, which the simulated time keeps pace with (stamps of readings and
  /// frames are simulated time).
  const Clock& clock() const { return clock_; }

  // RobotInterface and FrameSource, safe to call from any thread.
  std::vector<RangeReading> TakeRanges() override;
  const std::vector<TransducerPose>& Transducers() const override { return transducers_; }
  double MaxRange_m() const override { return max_range_m_; }
  OdometryReading Odometry() const override;
  void Drive(const DriveCommand& cmd) override;
  std::optional<CameraFrame> TakeFrame() override;

  /// Robot 0's ground truth as of the last step.
  RobotTruth truth() const;
  double sim_time_s() const;
  /// How far the simulator fell behind the clock at worst (s).
  double max_lag_s() const;
  std::uint64_t frames_rendered() const;
  const World& world() const { return sim_.world(); }
  const CameraConfig& camera_config() const { return config_.run.camera; }

 private:
  void Run();
  void StepOnce(TimePoint* next_frame);

  SimulatedRobotConfig config_;
  Rng rng_, fault_rng_, image_rng_;
  Simulator sim_;  // touched by the simulator thread only (and before Start())
  CameraRenderer camera_;
  ImageEffects effects_;
  std::vector<TransducerPose> transducers_;
  double max_range_m_;
  ScaledWallClock clock_;

  mutable std::mutex mu_;
  std::condition_variable done_cv_;
  std::vector<RangeReading> ranges_;  // guarded by mu_
  std::optional<CameraFrame> frame_;  // guarded by mu_
  DriveCommand command_;              // guarded by mu_
  OdometryReading odometry_;          // guarded by mu_
  RobotTruth truth_;                  // guarded by mu_
  double sim_time_s_ = 0.0;           // guarded by mu_
  double max_lag_s_ = 0.0;            // guarded by mu_
  std::uint64_t frames_ = 0;          // guarded by mu_

  std::atomic<bool> running_{false}, finished_{false};
  std::thread thread_;
};

}  // namespace sv
