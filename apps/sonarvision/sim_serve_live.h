#pragma once
// `sim serve --foxglove`: the first served robot's run streamed live (docs/live-view.md). A run
// log's scene holds one robot, so robot 0 is the one shown: its true pose and odometry at
// 10 Hz, each of its sonar readings and, with --camera-port, its camera frames. With
// --foxglove-teleop the viewer's Twist drives robot 0 in place of its ARCOS client while the
// viewer publishes (TeleopLatch: until 0.5 s after its last message), within the robot's limits.

#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include "live_options.h"
#include "sonarvision/nav/nav_run.h"
#include "sonarvision/nav/run_log_world.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/sim_server/arcos_server.h"

namespace sv::cli {

/// Robot 0 of a served simulator, to a RunLog without a file whose messages go to the live
/// view's server; inactive (every call a no-op) without --foxglove.
class ServeLiveView {
 public:
  ServeLiveView(const LiveViewRequest& request, const std::string& world_spec, const Simulator& sim)
      : limits_(sim.config().limits), name_(sim.robot_count() > 0 ? sim.truth(0).name : "") {
    CheckLiveViewRequest(request);
    if (request.foxglove.empty() || sim.robot_count() == 0) return;
    const RunLogScene scene = RunLogSceneFor(sim.world(), NavRunConfig{}.camera);
    server_ = StartLiveView(request, LogProfile::kJson, scene, "world", latch_.Sink());
    if (request.teleop) viewer_ = latch_.Source();
    RunLogOptions lo;
    lo.also = server_.get();
    log_ = std::make_unique<RunLog>("", scene, WorldYamlFor(world_spec), lo);
  }

  /// Sets the server's step hook (`step`, then this view's), its range hook and, with
  /// --foxglove-teleop, its drive override (robot 0 the viewer's while it publishes).
  void Attach(ArcosServer& server, Simulator& sim, std::function<void()> step) {
    server.SetRangeHook([this](int i, const RangeReading& x) { OnRange(i, x); });
    if (viewer_)
      server.SetDriveOverride([this](int i) { return i == 0 ? Viewer() : std::nullopt; });
    server.SetStepHook([this, &sim, step = std::move(step)] {
      step();
      OnStep(sim);
    });
  }
  /// After each batch of simulator steps (the server's thread).
  void OnStep(Simulator& sim) {
    if (!log_ || sim.now() < next_pose_) return;
    next_pose_ = sim.now() + std::chrono::milliseconds(100);
    const double t = ToSeconds(sim.now());
    log_->Pose(t, sim.truth(0).pose);
    log_->Odometry(t, sim.robot(0).Odometry());
    if (driving_) log_->Command(t, *driving_);
  }
  void OnRange(int robot, const RangeReading& r) {
    if (log_ && robot == 0) log_->Range(ToSeconds(r.stamp), r);
  }
  void OnFrame(int robot, double t_s, const ImageBgr& image) {
    if (log_ && robot == 0) log_->Image(t_s, image);
  }
  void Close(double t_s) {
    if (!log_) return;
    log_->Event(t_s, "info", "run", "end of serving");
    log_->Close();
  }

 private:
  // The viewer's command within the robot's limits, or none; says on stdout when the viewer
  // takes robot 0 and when it gives it back (the server's thread).
  std::optional<DriveCommand> Viewer() {
    std::optional<DriveCommand> c = viewer_();
    if (c) {
      c->forward_mps =
          std::clamp(c->forward_mps, -limits_.max_forward_mps, limits_.max_forward_mps);
      c->turn_radps = std::clamp(c->turn_radps, -limits_.max_turn_radps, limits_.max_turn_radps);
    }
    if (c.has_value() != driving_.has_value())
      std::cout << "robot " << name_
                << (c ? ": the viewer's teleop drives it"
                      : ": the viewer's teleop timed out, back to its ARCOS client's commands")
                << std::endl;
    driving_ = c;
    return c;
  }

  DriveLimits limits_;
  std::string name_;                                     // robot 0's
  TeleopLatch latch_;                                    // before server_: it outlives it
  std::function<std::optional<DriveCommand>()> viewer_;  // empty: no teleop
  std::optional<DriveCommand> driving_;                  // the viewer's, while it drives
  std::unique_ptr<FoxgloveServer> server_;               // before log_: it outlives the log
  std::unique_ptr<RunLog> log_;
  TimePoint next_pose_{};
};

}  // namespace sv::cli
