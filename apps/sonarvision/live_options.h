#pragma once
// `--foxglove [HOST:]PORT` (and `--foxglove-teleop`): a run served live to Foxglove or
// Lichtblick (docs/live-view.md).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/live/live_server.h"
#include "sonarvision/log/run_log.h"

namespace sv::cli {

/// What --foxglove and --foxglove-teleop say.
struct LiveViewRequest {
  std::string foxglove;  ///< "[HOST:]PORT"; empty: no live view
  bool teleop = false;   ///< --foxglove-teleop
};

/// Adds --foxglove to `app` (and --foxglove-teleop when `teleop`). A bare --foxglove serves at
/// 127.0.0.1:8765.
inline void AddFoxgloveOptions(CLI::App* app, LiveViewRequest* r, bool teleop = false) {
  app->add_option("--foxglove", r->foxglove,
                  "Serve the run live to Foxglove or Lichtblick (WebSocket) at [HOST:]PORT "
                  "(default 127.0.0.1:8765; 0.0.0.0:PORT for other machines)")
      ->expected(0, 1)
      ->default_str("8765");
  if (teleop)
    app->add_flag("--foxglove-teleop", r->teleop,
                  "With --foxglove: drive the robot from the viewer's Teleop panel (a JSON "
                  "Twist on any topic, forward linear.x, turn angular.z)");
}

/// The viewer's latest teleop command, held for 0.5 s: the robot stops following the viewer's
/// joystick half a second after its last message (a closed viewer does not leave it driving).
class TeleopLatch {
 public:
  /// What the server gives each Twist to (its thread).
  std::function<void(const DriveCommand&)> Sink() {
    return [this](const DriveCommand& c) {
      std::lock_guard<std::mutex> lock(mu_);
      cmd_ = c;
      at_ = std::chrono::steady_clock::now();
    };
  }
  /// The command while fresh (the control loop's thread).
  std::function<std::optional<DriveCommand>()> Source() {
    return [this]() -> std::optional<DriveCommand> {
      std::lock_guard<std::mutex> lock(mu_);
      if (!cmd_ || std::chrono::steady_clock::now() - at_ > std::chrono::milliseconds(500))
        return std::nullopt;
      return cmd_;
    };
  }

 private:
  std::mutex mu_;
  std::optional<DriveCommand> cmd_;
  std::chrono::steady_clock::time_point at_;
};

/// Throws InputError for --foxglove-teleop without --foxglove (there is no viewer to drive).
inline void CheckLiveViewRequest(const LiveViewRequest& r) {
  if (r.teleop && r.foxglove.empty())
    throw InputError("--foxglove-teleop: needs --foxglove [HOST:]PORT");
}

/// The live view's server for a run's channels, or null when --foxglove was not given. Prints
/// the URL on stderr.
inline std::unique_ptr<FoxgloveServer> StartLiveView(
    const LiveViewRequest& r, LogProfile profile, const RunLogScene& scene,
    const std::string& pose_frame = "world", std::function<void(const DriveCommand&)> teleop = {}) {
  CheckLiveViewRequest(r);
  if (r.foxglove.empty()) return nullptr;
  FoxgloveServerOptions o;
  ParseListenAddress(r.foxglove, "--foxglove", &o.host, &o.port);
  if (r.teleop) o.teleop = std::move(teleop);
  RunEncoderOptions eo;
  eo.pose_frame = pose_frame;
  auto server = std::make_unique<FoxgloveServer>(RunChannelTable(profile, scene, eo), o);
  std::fprintf(stderr, "foxglove: serving %s\n", server->url().c_str());
  std::fflush(stderr);
  return server;
}

}  // namespace sv::cli
