// Peak memory of loading a 140 m x 60 m floor plan at 2 cm from a PNG map through the world
// loader, and of a simulator on it with 1000 robots stepped for 1 s: the synthetic hospital
// (`hospital`, the default) or the generated building (`building`). One process per
// measurement, so VmHWM is this load's alone. Prints JSON.

#include <cstdio>
#include <filesystem>
#include <string>

#include "bench_worlds.h"
#include "floor_plan.h"
#include "sonarvision/sim/world_io.h"

int main(int argc, char** argv) {
  const auto root = std::filesystem::temp_directory_path() / "sv_floorplan_bench";
  const std::string arg = argc > 1 ? argv[1] : "hospital";
  if (arg == "--write") {
    // Make the maps in their own process so that the measuring process never held an image.
    sv::bench::WriteHospitalMap(root);
    sv::bench::WriteRosMapWorld(*sv::bench::BuildingGrid(1), "building", root / "building");
    return 0;
  }
  if (arg != "hospital" && arg != "building") {
    std::fprintf(stderr, "usage: %s --write | hospital | building\n", argv[0]);
    return 2;
  }
  const auto path = arg == "hospital" ? root / "world.yaml" : root / "building" / "world.yaml";
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "run '%s --write' first\n", argv[0]);
    return 2;
  }
  const std::size_t before = sv::bench::PeakRssBytes();
  std::printf("{\"plan\": \"%s\", \"peak_rss_before_load_mb\": %.1f", arg.c_str(), before / 1e6);
  {
    sv::World w = sv::LoadWorld(path.string());
    const std::size_t after_load = sv::bench::PeakRssBytes();
    std::printf(", \"grid_bytes_mb\": %.2f, \"peak_rss_after_load_mb\": %.1f",
                w.grid->MemoryBytes() / 1e6, after_load / 1e6);
    sv::SimConfig cfg;
    sv::Simulator sim(w, cfg, 1);
    sv::bench::PlaceRobots(sim, 1000, 3, arg == "building");
    for (int i = 0; i < 100; ++i) sim.Step();
    std::printf(", \"robots\": %d, \"sim_bytes_mb\": %.2f, \"peak_rss_with_1000_robots_mb\": %.1f",
                sim.robot_count(), sim.MemoryBytes() / 1e6, sv::bench::PeakRssBytes() / 1e6);
  }
  std::printf("}\n");
  return 0;
}
