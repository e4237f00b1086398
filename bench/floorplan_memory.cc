// Peak memory of loading the 140 m x 60 m hospital floor plan at 2 cm from a PNG map through
// the world loader, and of a simulator on it with 1000 robots. One process per measurement, so
// VmHWM is this load's alone. Prints JSON.

#include <cstdio>
#include <filesystem>
#include <string>

#include "bench_worlds.h"
#include "sonarvision/sim/world_io.h"

int main(int argc, char** argv) {
  const auto dir = std::filesystem::temp_directory_path() / "sv_floorplan_bench";
  if (argc > 1 && std::string(argv[1]) == "--write") {
    // Make the map in its own process so that the measuring process never held the image.
    sv::bench::WriteHospitalMap(dir);
    return 0;
  }
  const auto path = dir / "world.yaml";
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "run '%s --write' first\n", argv[0]);
    return 2;
  }
  const std::size_t before = sv::bench::PeakRssBytes();
  std::printf("{\"peak_rss_before_load_mb\": %.1f", before / 1e6);
  {
    sv::World w = sv::LoadWorld(path.string());
    const std::size_t after_load = sv::bench::PeakRssBytes();
    std::printf(", \"grid_bytes_mb\": %.2f, \"peak_rss_after_load_mb\": %.1f",
                w.grid->MemoryBytes() / 1e6, after_load / 1e6);
    sv::SimConfig cfg;
    cfg.track_clearance = false;
    sv::Simulator sim(w, cfg, 1);
    sv::bench::PlaceRobots(sim, 1000, 3);
    for (int i = 0; i < 100; ++i) sim.Step();
    std::printf(", \"robots\": %d, \"sim_bytes_mb\": %.2f, \"peak_rss_with_1000_robots_mb\": %.1f",
                sim.robot_count(), sim.MemoryBytes() / 1e6, sv::bench::PeakRssBytes() / 1e6);
  }
  std::printf("}\n");
  return 0;
}
