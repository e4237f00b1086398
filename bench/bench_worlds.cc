#include "bench_worlds.h"

#include <fstream>
#include <string>

#include "floor_plan.h"
#include "sonarvision/core/rng.h"

namespace sv::bench {

World ClutterWorld(int segments, std::uint64_t seed) {
  World w;
  w.name = "clutter-" + std::to_string(segments);
  w.size_m = {100, 100};
  auto wall = [&](Vec2 a, Vec2 b) {
    Wall x;
    x.segment = {a, b};
    w.walls.push_back(x);
  };
  wall({0, 0}, {100, 0});
  wall({100, 0}, {100, 100});
  wall({100, 100}, {0, 100});
  wall({0, 100}, {0, 0});
  Rng rng(seed);
  for (int i = 4; i < segments; ++i) {
    const Vec2 a{rng.Uniform(1, 99), rng.Uniform(1, 99)};
    const Vec2 b = a + UnitFromAngle(rng.Uniform(-kPi, kPi)) * rng.Uniform(0.2, 2.0);
    wall(a, b);
  }
  return w;
}

std::shared_ptr<OccupancyGrid> HospitalGrid() {
  const double res = 0.02;
  const int W = 7000, H = 3000;
  auto g = std::make_shared<OccupancyGrid>(W, H, res, Vec2{0, 0});
  auto fill = [&](double x0, double y0, double x1, double y1) {
    for (int iy = std::max(0, int(y0 / res)); iy < std::min(H, int(y1 / res)); ++iy) {
      for (int ix = std::max(0, int(x0 / res)); ix < std::min(W, int(x1 / res)); ++ix) {
        g->Set(ix, iy, true);
      }
    }
  };
  const double t = 0.1;
  fill(0, 0, 140, t);
  fill(0, 60 - t, 140, 60);
  fill(0, 0, t, 60);
  fill(140 - t, 0, 140, 60);
  // Two corridors (y 18-21 and 39-42); rooms 5 m wide between, doors 1 m wide.
  for (double cy : {18.0, 39.0}) {
    for (double y : {cy, cy + 3.0}) {
      for (double x = 0; x < 140; x += 5.0) {
        fill(x, y, x + 2.0, y + t);
        fill(x + 3.0, y, x + 5.0, y + t);
      }
    }
  }
  for (double x = 5; x < 140; x += 5.0) {
    fill(x, 0, x + t, 18);
    fill(x, 21 + t, x + t, 39);
    fill(x, 42 + t, x + t, 60);
  }
  // Some furniture in the rooms.
  Rng rng(17);
  for (int k = 0; k < 300; ++k) {
    const double x = rng.Uniform(1, 139), y = rng.Uniform(1, 59);
    if ((y > 17 && y < 22) || (y > 38 && y < 43)) continue;
    fill(x, y, x + rng.Uniform(0.3, 1.0), y + rng.Uniform(0.3, 1.0));
  }
  return g;
}

std::filesystem::path WriteHospitalMap(const std::filesystem::path& dir) {
  return WriteRosMapWorld(*HospitalGrid(), "hospital", dir);
}

void PlaceRobots(Simulator& sim, int n, std::uint64_t seed, bool enclosed) {
  Rng rng(seed);
  const Vec2 size = sim.world().size_m;
  for (int placed = 0, tries = 0; placed < n && tries < 200000; ++tries) {
    const Pose2 p{rng.Uniform(0.5, size.x - 0.5), rng.Uniform(0.5, size.y - 0.5),
                  rng.Uniform(-kPi, kPi)};
    if (sim.Collides(sim.Footprint(p), -1)) continue;
    bool inside = true;
    for (int k = 0; enclosed && inside && k < 8; ++k) {
      inside = sim.CastRay(p.position(), UnitFromAngle(k * kPi / 4), 200.0, -1).has_value();
    }
    if (!inside) continue;
    sim.AddRobot({"b" + std::to_string(placed), "p3at", p});
    ++placed;
  }
}

std::size_t PeakRssBytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  }
  return 0;
}

}  // namespace sv::bench
