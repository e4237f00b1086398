#pragma once
// Trajectory pictures (PNG and SVG, the same drawing): walls, doors, landmarks, boxes (sudden
// ones dashed), the occupancy map, marked points, each robot's path, and at intervals the robot
// with its eight sonar beams drawn to the range they read (as the fusion paper's Fig. 8).

#include <filesystem>
#include <string>
#include <vector>

#include "sonarvision/sim/runner.h"
#include "sonarvision/sim/world.h"

namespace sv {

struct TrajectoryPictureOptions {
  double max_side_px = 1600;   ///< the longer side of the picture
  double cones_every_s = 3.0;  ///< draw the robot and its sonar beams this often (0 = never)
  double cone_deg = 30.0;
  std::string title;  ///< a line of text at the top
  /// Points to mark (world frame), small teal dots under the paths: e.g. the feet of walls
  /// and jambs processor A's visual sonar found (NavRunOutput::floor_feet_world_m).
  std::vector<Vec2> marks_m;
  void Validate() const;
};

/// Writes `png` and/or `svg` (either may be empty) atomically.
void WriteTrajectoryPictures(const World& world, const RunResult& run,
                             const std::vector<TransducerPose>& transducers,
                             const TrajectoryPictureOptions& options,
                             const std::filesystem::path& png, const std::filesystem::path& svg);

}  // namespace sv
