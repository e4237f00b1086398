#pragma once
// A generated floor plan with the density of a real building (a hospital wing), as an occupancy
// grid: 140 m x 60 m at 2 cm, deterministic from a seed.

#include <cstdint>
#include <filesystem>
#include <memory>

#include "sonarvision/sim/occupancy_grid.h"

namespace sv::bench {

/// What the generator drew, for the benchmark's labels and the docs.
struct FloorPlanStats {
  int rooms = 0;      ///< enclosed rooms (each with at least one door)
  int doors = 0;      ///< door openings, corridor and connecting doors
  int furniture = 0;  ///< beds, desks, cabinets, tables, chairs, columns
  int corridors = 0;  ///< corridor runs (long and cross)
  double occupied_fraction = 0.0;
};

/// A multi-room building: an irregular outer wall (two notched corners, an entrance court) 30 cm
/// thick; three long corridors 2.4-2.8 m wide joined by cross corridors; two rows of rooms 2.8-7.5
/// m wide in each band between them (inner rooms open onto the corridor, outer ones through a
/// connecting door or the corridor), 10-14 cm partition walls with 0.9-1.2 m doors, some rooms
/// merged into wards, chamfered (diagonal) corners and a round stair core; columns along the
/// corridors; furniture in every room (beds, desks, cabinets, tables, chairs, some turned at random
/// angles) kept clear of the doors; walls with ragged 1-2 cell edges as a scanned plan has.
std::shared_ptr<OccupancyGrid> BuildingGrid(std::uint64_t seed, FloorPlanStats* stats = nullptr);

/// Writes a grid as a ROS map (dir/NAME.png + NAME.yaml) with a world file dir/world.yaml that
/// names it; returns the world file's path.
std::filesystem::path WriteRosMapWorld(const OccupancyGrid& grid, const std::string& name,
                                       const std::filesystem::path& dir);

}  // namespace sv::bench
