#pragma once
// Large worlds for benchmarks, built in code.

#include <cstdint>
#include <filesystem>

#include "sonarvision/sim/simulator.h"
#include "sonarvision/sim/world.h"

namespace sv::bench {

/// A 100 m x 100 m world with `segments` random wall segments (0.2-2 m) inside a boundary.
World ClutterWorld(int segments, std::uint64_t seed);

/// A hospital-like floor plan, 140 m x 60 m at 2 cm: outer walls, two long corridors, rooms
/// 5 m wide with doors, 10 cm thick walls.
std::shared_ptr<OccupancyGrid> HospitalGrid();

/// Writes HospitalGrid() as a ROS map (PNG + YAML) into dir; returns the YAML path.
std::filesystem::path WriteHospitalMap(const std::filesystem::path& dir);

/// Adds n robots at random free poses; `enclosed`: only where rays in eight directions all meet
/// something (inside a building's outer wall, as `sim run --robots` places them).
void PlaceRobots(Simulator& sim, int n, std::uint64_t seed, bool enclosed = false);

/// Peak resident memory of this process so far (VmHWM), bytes.
std::size_t PeakRssBytes();

}  // namespace sv::bench
