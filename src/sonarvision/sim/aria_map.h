#pragma once
// Reading ARIA/MobileSim "2D-Map" files (docs/aria-map.md): walls from LINES, obstacle points
// from DATA, boxes, the robot's start, goals and forbidden lines from the Cairn objects.
// Every problem is one InputError line: "file:line: section: rule".

#include <string>
#include <string_view>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/sim/world.h"

namespace sv {

/// One `Cairn:` object of a map, in metres and radians, in the map's own frame.
struct AriaCairn {
  std::string type;   ///< "Dock", "Goal", "ForbiddenLine", "Sim.BoxObstacle", ...
  std::string label;  ///< the quoted name after the icon ("" if none)
  Pose2 pose;         ///< x, y from mm, heading from degrees
  bool has_extent = false;
  Vec2 from_m, to_m;  ///< the line's ends or the rectangle's corners, when has_extent
  int line = 0;       ///< line number in the file
};

/// What a 2D-Map file holds, converted to metres (nothing shifted yet).
struct AriaMap {
  std::vector<Segment> lines_m;        ///< LINES section
  std::vector<Vec2> points_m;          ///< DATA section
  double resolution_m = 0.1;           ///< `Resolution:` (mm in the file); 100 mm if absent
  std::vector<AriaCairn> cairns;       ///< every Cairn, known type or not
  std::vector<std::string> map_infos;  ///< the `MapInfo:` declarations, verbatim
  std::vector<std::string> notes;      ///< what was read but not used (unknown cairn types, ...)
};

/// Parses 2D-Map text; `filename` is used in messages.
AriaMap ParseAriaMap(std::string_view text, const std::string& filename);

/// The map's goals (Goal, GoalWithHeading cairns) as named poses in the world's frame.
struct NamedPose {
  std::string name;
  Pose2 pose;
};

/// Where a map's content lands in the world: world = map + offset_m (the world starts at
/// (0,0) with a 1 m margin around everything the map holds).
struct AriaPlacement {
  Vec2 offset_m;
  Vec2 size_m;
};

/// The placement of `map`'s content in a world.
AriaPlacement PlaceAriaMap(const AriaMap& map);

/// The world a map describes: LINES become walls, DATA points occupied cells of a grid of
/// the map's resolution, Sim.BoxObstacle boxes, the first Dock/Home cairn the start of robot
/// "r0". Goals and forbidden lines have no place in World (see AriaGoals, AriaForbiddenLines).
World AriaMapToWorld(const AriaMap& map, const std::string& name);

/// The map's goals in the world's frame.
std::vector<NamedPose> AriaGoals(const AriaMap& map);

/// The map's forbidden lines (ForbiddenLine cairns) in the world's frame; they are not walls.
std::vector<Segment> AriaForbiddenLines(const AriaMap& map);

/// World YAML for the map's walls, boxes and robot start; the DATA points are listed as a
/// comment count only (the YAML format has no point obstacles; LoadWorld rasterises them).
std::string AriaMapToYaml(const AriaMap& map, const std::string& name);

/// Reads and converts a .map file (at most 16 MiB).
World LoadAriaMapWorld(const std::string& path);

/// Reads a .map file and returns its world YAML (AriaMapToYaml).
std::string AriaMapYamlFor(const std::string& path);

}  // namespace sv
