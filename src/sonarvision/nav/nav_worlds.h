#pragma once
// Worlds for the fusion paper's navigation experiments: a straight corridor ending in a wall
// with a narrow door in it, off the corridor's centre line, leading into a small room. When the
// world has the landmark, its two blue circles flank the door, one on each wall piece beside
// the gap, at the camera's height band, so that heading for the landmark's midpoint is heading
// for the door (the paper: "the landmark is attached on a narrow place as a door").
//
// Kinds, all drawn from one seeded layout so that kind X and kind Y of seed S share the
// corridor, the door and the start:
//  - door:     the landmark marks the door;
//  - plain:    no landmark (the paper's Fig. 10b: the robot should keep to the corridor centre);
//  - obstacle: the landmark, and a person-sized pillar (four boxes turned by 22.5 deg, 0.4 m
//              across, 1.7 m tall) that appears in the robot's way when it is about 2 m
//              from it (at cruise speed), so vision alone would walk into it;
//  - trap:     the landmark, and a local minimum between the start and the door, one of three
//              (by the seed): a U-shaped dead end open toward the robot, a box turned by 45 deg
//              with its corner toward the robot, or a wall across the corridor with a gap at
//              the side away from the door. Each is a low obstacle (0.45 m) on the line to the
//              door, so the landmark stays in view above it and pulls the robot into it.
// Specs, registered with sim/world_specs.h: "nav-door:SEED", "nav-plain:SEED",
// "nav-obstacle:SEED", "nav-trap:SEED"; the built-in worlds "door", "door-plain", "door-obstacle"
// and "door-fig8" are one fixed layout.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/sim/world.h"

namespace sv {

enum class NavWorldKind { kDoor, kPlain, kObstacle, kTrap };
const char* ToString(NavWorldKind k);

/// The trap of a kTrap world.
enum class NavTrap { kNone, kU, kCorner, kClosed };
const char* ToString(NavTrap t);  ///< "none", "u", "corner", "closed"

/// A box of a trap (metres, degrees).
struct NavBox {
  Vec2 center;
  double size_x_m = 0.1, size_y_m = 0.1;
  double heading_deg = 0.0;
};

/// The geometry of one navigation world (everything in metres, corridor along +x).
struct NavLayout {
  NavWorldKind kind = NavWorldKind::kDoor;
  std::uint64_t seed = 0;
  double length_m = 12.0;  ///< corridor from x = 0 to x = length_m (the end wall)
  double y0_m = 1.0;       ///< corridor from y = y0_m to y = y0_m + width_m
  double width_m = 2.4;
  double door_y_m = 2.6;       ///< centre of the door in the end wall (world frame)
  double door_width_m = 0.75;  ///< random layouts: 0.70-0.85 (the robot is 0.505 wide)
  double room_depth_m = 3.0;
  bool landmark = true;
  double landmark_radius_m = 0.15;
  double landmark_spacing_m = 1.2;
  double landmark_height_m = 0.7;
  Pose2 start{1.0, 2.2, 0.0};
  bool obstacle = false;
  Vec2 obstacle_center;
  double obstacle_size_m = 0.4;
  double obstacle_height_m = 1.7;
  double obstacle_appear_s = 0.0;
  NavTrap trap = NavTrap::kNone;
  std::vector<NavBox> trap_boxes;
  double trap_height_m = 0.45;
  /// The paper's Fig. 8: a second landmark where it cannot be detected (on a side wall, seen
  /// at a grazing angle), and a box to avoid on the way. Only builtin:door-fig8 has them.
  bool figure8 = false;
  /// The door's centre point and the corridor's centre line.
  Vec2 DoorCenter() const { return {length_m, door_y_m}; }
  double CentreLineY() const { return y0_m + width_m / 2; }
};

/// The layout of kind `kind` for `seed` (seed 0 is the fixed layout of builtin:door).
NavLayout MakeNavLayout(NavWorldKind kind, std::uint64_t seed);
/// World YAML for a layout.
std::string NavWorldYaml(const NavLayout& layout);
/// Parses "nav-door:SEED" / "nav-plain:SEED" / "nav-obstacle:SEED" / "nav-trap:SEED" /
/// "builtin:door" /
/// "builtin:door-plain"; nullopt for any other spec. Throws InputError on a bad seed.
std::optional<NavLayout> NavLayoutForSpec(const std::string& spec);
/// Registers the specs above with sim/world_specs.h (once; later calls do nothing). The
/// harness's functions that load worlds by spec call it; a program that loads them through the
/// simulator's LoadWorld() alone calls it first.
void RegisterNavWorlds();
/// LoadWorld() (sim/world_io.h) with these worlds registered.
World LoadNavWorld(const std::string& spec);

}  // namespace sv
