#pragma once
// What a run log says about the place and the robot, without the simulator: the walls, boxes
// and landmark circles to draw (the world's 3-D scene), and the robot's rig (where the sonar
// transducers and the camera sit on base_link, and the camera's intrinsics). The simulator's
// World converts to it in nav (nav/run_log_world.h); `robot run` and the ROS node give only
// the rig.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/robot/robot.h"
#include "sonarvision/sonar/ring.h"

namespace sv {

/// An RGB colour, 0..255 per channel.
struct LogColor {
  std::uint8_t r = 176, g = 176, b = 176;
};

/// Where the sensors sit on the robot (base_link: x forward, y left, z up, from the floor
/// under the robot's centre) and what they are.
struct RunLogRig {
  std::vector<TransducerPose> sonars = Pioneer3AtFrontRing();  ///< in base_link's plane
  double sonar_height_m = 0.22;
  double sonar_fov_rad = 30.0 * M_PI / 180.0;  ///< the cone's full opening
  double sonar_min_m = 0.1, sonar_max_m = 5.0;
  double camera_forward_m = 0.10, camera_height_m = 0.40;
  double camera_pitch_rad = 0.0;  ///< positive looks up
  int image_width = 320, image_height = 240;
  double focal_px = 160.0 / std::tan(24.0 * M_PI / 180.0);  ///< 48 degrees horizontal
  double cx_px = 160.0, cy_px = 120.0;
};

/// The world's 3-D scene and the robot's rig, in the world frame (metres, radians).
struct RunLogScene {
  /// A wall: a vertical face standing on the floor along a segment.
  struct Wall {
    Vec2 a, b;
    double height_m = 2.0;
    LogColor color;
  };
  /// A box standing on the floor.
  struct Block {
    Pose2 pose;
    double length_m = 0.5, width_m = 0.5, height_m = 0.5;
    LogColor color;
  };
  /// A painted circle on a wall (the landmark's), facing along `facing` (a unit vector).
  struct Disc {
    Vec2 center, facing;
    double height_m = 1.0, radius_m = 0.1;
    LogColor color;
  };
  std::string name;
  std::vector<Wall> walls;
  std::vector<Block> blocks;
  std::vector<Disc> discs;
  RunLogRig rig;
};

}  // namespace sv
