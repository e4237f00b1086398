#pragma once
// Arenas for the recognition paper (section 3.2, Fig. 1): a 3 m x 3 m arena with low light
// walls and a light floor, and a few objects standing in it at random, each a box (rectangular
// in silhouette) or a pyramid (triangular in silhouette from every side), of varied size,
// colour and heading, under varied lighting. Spec: "shapes:SEED".

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sonarvision/core/geometry.h"

namespace sv {

enum class ShapeClass { kTriangle, kRectangle };
const char* ToString(ShapeClass c);  ///< "triangle", "rectangle" (the ARFF class values)

struct ShapeObject {
  ShapeClass shape = ShapeClass::kRectangle;
  Pose2 pose;
  double length_m = 0.15, width_m = 0.15, height_m = 0.15;
  unsigned char r = 0, g = 0, b = 0;
};

struct ShapeArena {
  std::uint64_t seed = 0;
  double size_m = 3.0;
  double wall_height_m = 0.35;
  unsigned char floor_grey = 225, wall_grey = 235;
  std::vector<ShapeObject> objects;
  Pose2 start;
  double illumination = 1.0;  ///< the webcam's lighting gain for this arena
};

/// The arena of `seed`: 3-5 objects at least 0.6 m apart, about half of each class; the robot
/// starts at least 0.5 m from every object and 0.3 m from the walls.
ShapeArena MakeShapeArena(std::uint64_t seed);
std::string ShapeArenaYaml(const ShapeArena& arena);
/// A bare 3 m arena (white walls 0.35 m high, a light floor) with one object at (1.5, 1.5):
/// `shape` "box", "pyramid" or "prism", 0.16 m across, 0.18 m tall, turned by heading_deg;
/// an empty `shape` leaves the arena empty. For tests and first experiments.
std::string OneObjectArenaYaml(const std::string& shape, double heading_deg);
/// The arena for a "shapes:SEED" spec, or nullopt for any other spec.
std::optional<ShapeArena> ShapeArenaForSpec(const std::string& spec);
/// Registers "shapes:SEED" with sim/world_specs.h (once; later calls do nothing), for programs
/// that load arenas by spec through the simulator's LoadWorld().
void RegisterShapeWorlds();

}  // namespace sv
