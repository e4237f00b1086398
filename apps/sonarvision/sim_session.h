#pragma once
// What `sim run` and `demo` share: run a controller in a world and write the outputs.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sonarvision/core/rng.h"
#include "sonarvision/log/run_channels.h"
#include "sonarvision/sim/simulator.h"

namespace sv::cli {

struct SimRunRequest {
  std::string world = "builtin:corridor";
  std::string controller = "wander";
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  std::filesystem::path out = "out";
  int extra_robots = 0;
  bool realtime = false;
  double step_ms = 10.0;
  bool progress = true;
  std::filesystem::path record;  ///< non-empty: save robot 0's camera frames (PNG) here
  std::filesystem::path log;     ///< non-empty: robot 0's run as an MCAP log
  LogProfile log_profile = LogProfile::kJson;  ///< --log-profile
  std::string foxglove;                        ///< --foxglove [HOST:]PORT; empty: none
  std::filesystem::path robot_params;  ///< --robot-params: every robot's body and sonar ring
  const std::atomic<bool>* interrupted = nullptr;  ///< stop early (SIGINT), files finished
};

/// Adds n robots at random free poses inside the walls (names x0, x1, ...). Throws InputError
/// when no free space is found.
void PlaceExtraRobots(Simulator& sim, int n, Rng& rng);

/// Runs the request, writes DIR/trajectory.png, DIR/trajectory.svg and DIR/run.json, and returns
/// the summary that run.json holds.
nlohmann::json RunSimulation(const SimRunRequest& req);

/// Prints a progress line (with an estimate of the time left) on stderr when it is a terminal.
class Progress {
 public:
  explicit Progress(std::string label, bool enabled);
  void Update(double done, double total);
  void Finish();

 private:
  std::string label_;
  bool enabled_;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace sv::cli
