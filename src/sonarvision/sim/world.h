#pragma once
// The world model the simulator runs: walls, doors, boxes, landmarks, robots and an optional
// occupancy grid. Worlds come from YAML files (docs/world-format.md), from the built-in set
// (`builtin:NAME`) or from the random generator (`random:SEED`).

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/sim/occupancy_grid.h"

namespace sv {

/// An RGB colour, 0..255 per channel.
struct Rgb {
  unsigned char r = 176, g = 176, b = 176;
  bool operator==(const Rgb&) const = default;
};

/// A wall segment standing on the floor. Polygons and boxes become walls too; a box's walls
/// carry its appearance time so a sudden obstacle can be modelled.
struct Wall {
  Segment segment;
  double height_m = 2.0;
  Rgb color;
  std::string texture;  ///< optional texture name ("", "brick", "stripes", ...)
  double appear_s = -std::numeric_limits<double>::infinity();
  int box = -1;  ///< index of the box this wall belongs to, or -1
};

/// A door: a gap of `width_m` cut in a wall, centred at `center`.
struct Door {
  Vec2 center;
  double width_m = 0.9;
  Vec2 along;  ///< unit vector along the wall the door is cut in
};

/// The solid standing on a box's footprint. Seen from the side, a box is a rectangle and a
/// pyramid a triangle from every direction; a prism (a ridge along the length) is a triangle
/// seen along its length and a rectangle across it.
enum class BoxShape { kBox, kPyramid, kPrism };
const char* ToString(BoxShape s);

/// A box obstacle (a rectangle in plan, extruded to its height) or a shaped object on the
/// same footprint.
struct Box {
  Pose2 pose;  ///< centre and heading
  double length_m = 0.5, width_m = 0.5, height_m = 0.5;
  BoxShape shape = BoxShape::kBox;
  /// Height of the solid above the footprint point `local` (box frame: x along the length).
  double HeightAt(Vec2 local) const;
  Rgb color{139, 90, 43};
  double appear_s = -std::numeric_limits<double>::infinity();
  OrientedBox Footprint() const { return {pose, length_m / 2, width_m / 2}; }
};

/// The fusion paper's landmark: two blue circles side by side, painted on a wall face.
struct Landmark {
  Vec2 center;  ///< on the wall, midway between the circles
  Vec2 facing;  ///< unit normal of the painted face (points into the free space it faces)
  double radius_m = 0.1;
  double spacing_m = 0.3;  ///< centre-to-centre distance of the circles
  double height_m = 1.0;   ///< height of the circle centres above the floor
  Rgb color{0, 0, 255};
  /// Centres of the left and right circle, as seen by a viewer facing the landmark.
  Vec2 LeftCircle() const;
  Vec2 RightCircle() const;
};

/// A shape painted on a wall face (distractors for the landmark detector): a circle of
/// radius_m, or a rectangle width_m x tall_m, centred at `center` on the wall at height_m.
struct WallDecal {
  enum class Shape { kCircle, kRectangle } shape = Shape::kCircle;
  Vec2 center;
  Vec2 facing;  ///< unit normal of the painted face
  double height_m = 1.0;
  double radius_m = 0.1;
  double width_m = 0.2, tall_m = 0.2;
  Rgb color{0, 0, 255};
};

/// A coloured patch on the floor (e.g. a blue mat), a rectangle in plan.
struct FloorPatch {
  Pose2 pose;
  double length_m = 1.0, width_m = 1.0;
  Rgb color{0, 0, 255};
};

/// A robot to place in the world.
struct RobotSpec {
  std::string name;
  std::string model = "p3at";
  Pose2 start;
};

struct World {
  std::string name;
  Vec2 size_m{10, 10};  ///< extent from (0,0); used for pictures and random placement
  Rgb floor_color{120, 114, 104};
  std::vector<Wall> walls;
  std::vector<Door> doors;
  std::vector<Box> boxes;
  std::vector<Landmark> landmarks;
  std::vector<WallDecal> decals;
  std::vector<FloorPatch> floor_patches;
  std::vector<RobotSpec> robots;
  std::shared_ptr<const OccupancyGrid> grid;  ///< optional floor plan
  std::string source;                         ///< file name or builtin:/random: spec
};

}  // namespace sv
