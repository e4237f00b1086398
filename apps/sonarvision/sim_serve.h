#pragma once
// `sonarvision sim serve`: the simulator as MobileSim serves it, plus what a test bench wants
// around it: robots on TCP ports or pseudo-terminals, each robot's camera as an MJPEG stream,
// and on exit the simulator's truth (collisions, clearance, the landmark door) with the true
// trajectories as pictures.

#include <cstdint>
#include <filesystem>
#include <string>

namespace sv::cli {

struct SimServeRequest {
  std::string world = "builtin:door";
  std::string address = "127.0.0.1";
  std::string subclass = "p3at";
  int port = 8101;
  int robots = 0;  ///< robots served (0: the world's own); extra ones at random free poses
  bool pty = false;
  int camera_port = -1;  ///< robot i's MJPEG stream on camera_port + i (-1: none; 0: any)
  double duration_s = 0.0;
  double time_scale = 1.0;
  std::uint64_t seed = 1;
  std::filesystem::path out;  ///< summary.json + trajectory.png/.svg on exit ("" none)
  bool edge_echoes = false;
  std::filesystem::path robot_params;  ///< --robot-params: the served model, body and sonars
  std::string foxglove;                ///< --foxglove [HOST:]PORT: robot 0 live; empty: none
  bool foxglove_teleop = false;        ///< --foxglove-teleop: the viewer's Twist drives robot 0
};

int RunSimServe(const SimServeRequest& request);

}  // namespace sv::cli
