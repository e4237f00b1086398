// Simulator throughput: ray casts against the spatial index (vs a linear scan, the baseline, in
// the same run) and closed-loop stepping of 1..1000 wandering robots in three worlds.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "bench_worlds.h"
#include "floor_plan.h"
#include "sonarvision/core/rng.h"
#include "sonarvision/fusion/wander.h"
#include "sonarvision/sim/point_grid.h"
#include "sonarvision/sim/segment_grid.h"
#include "sonarvision/sim/sonar_model.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/sonar/ring.h"

namespace sv::bench {
namespace {

std::vector<IndexedSegment> Segments(const World& w) {
  std::vector<IndexedSegment> s;
  for (const auto& x : w.walls) s.push_back({x.segment, x.appear_s});
  return s;
}

struct Rays {
  std::vector<Vec2> origins, dirs;
};
Rays RandomRays(int n, double size) {
  Rng rng(99);
  Rays r;
  for (int i = 0; i < n; ++i) {
    r.origins.push_back({rng.Uniform(1, size - 1), rng.Uniform(1, size - 1)});
    r.dirs.push_back(UnitFromAngle(rng.Uniform(-kPi, kPi)));
  }
  return r;
}

// Ray casts of 5 m against N segments in 100 m x 100 m, through the uniform-grid index.
void BM_SegmentGrid_Cast(benchmark::State& state) {
  const World w = ClutterWorld(static_cast<int>(state.range(0)), 1);
  const SegmentGrid grid(Segments(w));
  const Rays rays = RandomRays(4096, 100);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto h = grid.Cast(rays.origins[i & 4095], rays.dirs[i & 4095], 5.0, 0.0);
    hits += h.has_value();
    ++i;
  }
  benchmark::DoNotOptimize(hits);
  state.counters["rays_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SegmentGrid_Cast)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000);

// The baseline: the same rays tested against every segment.
void BM_LinearScan_Cast(benchmark::State& state) {
  const World w = ClutterWorld(static_cast<int>(state.range(0)), 1);
  const auto segs = Segments(w);
  const Rays rays = RandomRays(4096, 100);
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    double best = 5.0;
    const Vec2 o = rays.origins[i & 4095], d = rays.dirs[i & 4095];
    for (const auto& s : segs) {
      const double t = RaySegment(o, d, s.segment);
      if (t >= 0 && t < best) best = t;
    }
    sum += best;
    ++i;
  }
  benchmark::DoNotOptimize(sum);
  state.counters["rays_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LinearScan_Cast)->Arg(100)->Arg(1000)->Arg(10000);

// 5 m ray casts through `grid` (140 m x 60 m at 2 cm) from 4096 random free points in random
// directions; counter rays_per_s.
void CastFromFreePoints(benchmark::State& state, const OccupancyGrid& grid) {
  Rng rng(5);
  std::vector<Vec2> o, d;
  while (o.size() < 4096) {
    const Vec2 p{rng.Uniform(1, 139), rng.Uniform(1, 59)};
    if (grid.Occupied(int(p.x / 0.02), int(p.y / 0.02))) continue;
    o.push_back(p);
    d.push_back(UnitFromAngle(rng.Uniform(-kPi, kPi)));
  }
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    hits += grid.Cast(o[i & 4095], d[i & 4095], 5.0).has_value();
    ++i;
  }
  benchmark::DoNotOptimize(hits);
  state.counters["rays_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}

// Ray casts in the occupancy-grid floor plan (140 m x 60 m at 2 cm).
void BM_OccupancyGrid_Cast(benchmark::State& state) {
  static const auto grid = HospitalGrid();
  CastFromFreePoints(state, *grid);
}
BENCHMARK(BM_OccupancyGrid_Cast);

// Clearance() as a visit of every cell of its search square (the baseline): the minimum of
// max(0, distance from the box to the cell's centre - half a cell), starting from radius_m.
double ClearanceOfEveryCell(const OccupancyGrid& g, const OrientedBox& box, double radius_m) {
  const double res = g.resolution_m(), r = box.BoundingRadius() + radius_m;
  const Vec2 c = box.pose.position() - g.origin_m();
  const int x0 = std::max(0, int(std::floor((c.x - r) / res)));
  const int x1 = std::min(g.width() - 1, int(std::floor((c.x + r) / res)));
  const int y0 = std::max(0, int(std::floor((c.y - r) / res)));
  const int y1 = std::min(g.height() - 1, int(std::floor((c.y + r) / res)));
  const BoxTester tester(box);
  double best = radius_m;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      if (!g.Occupied(ix, iy)) continue;
      const Vec2 l =
          tester.ToLocal({g.origin_m().x + (ix + 0.5) * res, g.origin_m().y + (iy + 0.5) * res});
      const double dx = std::max(0.0, std::abs(l.x) - box.half_length_m);
      const double dy = std::max(0.0, std::abs(l.y) - box.half_width_m);
      best = std::min(best, std::max(0.0, std::hypot(dx, dy) - res / 2));
    }
  }
  return best;
}

// 1024 P3-AT footprints at random poses of the building plan (seeded) that meet no occupied
// cell and satisfy `keep`.
template <typename Keep>
std::vector<OrientedBox> FreeFootprints(const OccupancyGrid& grid, std::uint64_t seed,
                                        Keep&& keep) {
  Rng rng(seed);
  std::vector<OrientedBox> boxes;
  while (boxes.size() < 1024) {
    const OrientedBox b{{rng.Uniform(2, 138), rng.Uniform(2, 58), rng.Uniform(-kPi, kPi)},
                        kP3atLength_m / 2,
                        kP3atWidth_m / 2};
    if (!grid.Collides(b) && keep(b)) boxes.push_back(b);
  }
  return boxes;
}

// Footprint clearance in the building plan from 1024 random free poses, searched out to R cm:
// OccupancyGrid::Clearance (A = 0) and the visit of every cell (A = 1), checked equal first.
void BM_OccupancyGrid_Clearance(benchmark::State& state) {
  static const auto grid = BuildingGrid(1);
  const double radius = double(state.range(0)) / 100.0;
  const std::vector<OrientedBox> boxes =
      FreeFootprints(*grid, 8, [](const OrientedBox&) { return true; });
  for (const auto& b : boxes) {
    if (grid->Clearance(b, radius) != ClearanceOfEveryCell(*grid, b, radius)) {
      state.SkipWithError("Clearance differs from the visit of every cell");
      return;
    }
  }
  const bool every_cell = state.range(1) != 0;
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const OrientedBox& b = boxes[i++ & 1023];
    sum += every_cell ? ClearanceOfEveryCell(*grid, b, radius) : grid->Clearance(b, radius);
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(every_cell ? "every cell (baseline)" : "block bounds");
}
BENCHMARK(BM_OccupancyGrid_Clearance)->ArgsProduct({{30, 200}, {0, 1}});

// Footprint clearance in the building plan from 1024 random free poses with a map cell within
// R cm, searched out to R cm: OccupancyGrid::ClearanceOutside (A = 0, the cells with a free
// neighbour) against Clearance (A = 1, every occupied cell, the baseline), checked equal first.
void BM_OccupancyGrid_ClearanceOutside(benchmark::State& state) {
  static const auto grid = BuildingGrid(1);
  const double radius = double(state.range(0)) / 100.0;
  const std::vector<OrientedBox> boxes = FreeFootprints(
      *grid, 9, [&](const OrientedBox& b) { return grid->Clearance(b, radius) < radius; });
  for (const auto& b : boxes) {
    if (grid->ClearanceOutside(b, BoxTester(b), radius) != ClearanceOfEveryCell(*grid, b, radius)) {
      state.SkipWithError("ClearanceOutside differs from the visit of every cell");
      return;
    }
  }
  std::vector<BoxTester> testers;
  for (const auto& b : boxes) testers.emplace_back(b);
  const bool every_occupied = state.range(1) != 0;
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    sum += every_occupied ? grid->Clearance(boxes[k], testers[k], radius)
                          : grid->ClearanceOutside(boxes[k], testers[k], radius);
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(every_occupied ? "every occupied cell (baseline)" : "cells with a free neighbour");
}
BENCHMARK(BM_OccupancyGrid_ClearanceOutside)->ArgsProduct({{5, 30}, {0, 1}});

// Ray casts of 5 m in the generated building (140 m x 60 m at 2 cm, many small rooms), from
// random free points.
void BM_OccupancyGrid_CastBuilding(benchmark::State& state) {
  static const auto grid = BuildingGrid(1);
  CastFromFreePoints(state, *grid);
}
BENCHMARK(BM_OccupancyGrid_CastBuilding);

// Ray casts of 5 m in the generated building from 4096 random free points: OccupancyGrid::Cast
// (A = 0) and the plain cell-by-cell walk (A = 1, the baseline), checked first to give the same
// hits, normals and (within rounding) distances.
void BM_OccupancyGrid_CastVsCellWalk(benchmark::State& state) {
  static const auto grid = BuildingGrid(1);
  const OccupancyGrid& g = *grid;
  Rng rng(5);
  std::vector<Vec2> o, d;
  while (o.size() < 4096) {
    const Vec2 p{rng.Uniform(1, 139), rng.Uniform(1, 59)};
    if (g.Occupied(int(p.x / 0.02), int(p.y / 0.02))) continue;
    o.push_back(p);
    d.push_back(UnitFromAngle(rng.Uniform(-kPi, kPi)));
  }
  for (std::size_t k = 0; k < o.size(); ++k) {
    const auto a = g.Cast(o[k], d[k], 5.0), b = CastCellByCell(g, o[k], d[k], 5.0);
    if (a.has_value() != b.has_value() ||
        (a && (std::abs(a->distance_m - b->distance_m) > 1e-9 || !(a->normal == b->normal)))) {
      state.SkipWithError("Cast differs from the cell-by-cell walk");
      return;
    }
  }
  const bool cells = state.range(0) != 0;
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 4095;
    hits += (cells ? CastCellByCell(g, o[k], d[k], 5.0) : g.Cast(o[k], d[k], 5.0)).has_value();
  }
  benchmark::DoNotOptimize(hits);
  state.counters["rays_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
  state.SetLabel(cells ? "cell by cell (baseline)" : "two-level walk");
}
BENCHMARK(BM_OccupancyGrid_CastVsCellWalk)->Arg(0)->Arg(1);

// Surface normals at 4096 random boundary cells of the building (occupied, a free 4-neighbour):
// OccupancyGrid::EstimateNormal (A = 0) and the fit over every cell (A = 1), checked equal first.
void BM_OccupancyGrid_Normal(benchmark::State& state) {
  static const auto grid = BuildingGrid(1);
  const OccupancyGrid& g = *grid;
  Rng rng(6);
  struct Query {
    int ix, iy;
    Vec2 dir;
  };
  std::vector<Query> q;
  while (q.size() < 4096) {
    const int ix = int(rng.UniformInt(std::uint64_t(g.width())));
    const int iy = int(rng.UniformInt(std::uint64_t(g.height())));
    if (!g.Occupied(ix, iy) || (g.Occupied(ix - 1, iy) && g.Occupied(ix + 1, iy) &&
                                g.Occupied(ix, iy - 1) && g.Occupied(ix, iy + 1))) {
      continue;
    }
    q.push_back({ix, iy, UnitFromAngle(rng.Uniform(-kPi, kPi))});
  }
  const Vec2 face{0.0, -1.0};
  for (const auto& x : q) {
    const Vec2 a = g.EstimateNormal(x.ix, x.iy, x.dir, face);
    const Vec2 b = EstimateNormalEveryCell(g, x.ix, x.iy, x.dir, face);
    if (a.x != b.x || a.y != b.y) {
      state.SkipWithError("EstimateNormal differs from the fit over every cell");
      return;
    }
  }
  const bool every_cell = state.range(0) != 0;
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & 4095];
    sum += (every_cell ? EstimateNormalEveryCell(g, x.ix, x.iy, x.dir, face)
                       : g.EstimateNormal(x.ix, x.iy, x.dir, face))
               .x;
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(every_cell ? "every cell (baseline)" : "block words");
}
BENCHMARK(BM_OccupancyGrid_Normal)->Arg(0)->Arg(1);

enum WorldKind { kOffice = 0, kClutter10k = 1, kHospital = 2, kBuilding = 3 };
World MakeWorld(int kind);
const char* kWorldNames[] = {"office", "clutter10k", "hospital", "building"};

World MakeWorld(int k) {
  switch (k) {
    case kOffice:
      return LoadWorld("builtin:office");
    case kClutter10k:
      return ClutterWorld(10000, 1);
    case kHospital: {
      World w;
      w.name = "hospital";
      w.size_m = {140, 60};
      static const auto grid = HospitalGrid();
      w.grid = grid;
      return w;
    }
    case kBuilding: {
      World w;
      w.name = "building";
      w.size_m = {140, 60};
      static const auto grid = BuildingGrid(1);
      w.grid = grid;
      return w;
    }
  }
  return {};
}

// Sonar firings alone: the 30 deg cone of 5 rays with the incidence model, noise, dropouts and
// false echoes, from random free poses in world W. Counter: rays per CPU second.
void BM_SonarModel_Fire(benchmark::State& state) {
  World w = MakeWorld(static_cast<int>(state.range(0)));
  w.robots.clear();
  const Simulator sim(w, SimConfig{}, 1);
  const SonarModel model(SonarModelConfig{});
  Rng rng(3);
  std::vector<Pose2> poses;
  while (poses.size() < 1024) {
    const Pose2 p{rng.Uniform(0.5, w.size_m.x - 0.5), rng.Uniform(0.5, w.size_m.y - 0.5),
                  rng.Uniform(-kPi, kPi)};
    if (!sim.Collides(sim.Footprint(p), -1)) poses.push_back(p);
  }
  std::size_t i = 0;
  double sum = 0;
  const std::uint64_t rays0 = sim.rays_cast();
  for (auto _ : state) {
    const auto m = model.Fire(
        poses[i & 1023], [&](Vec2 o, Vec2 d, double max_m) { return sim.CastRay(o, d, max_m, -1); },
        rng);
    sum += m.range_m;
    ++i;
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(kWorldNames[state.range(0)]);
  state.counters["rays_per_s"] =
      benchmark::Counter(double(sim.rays_cast() - rays0), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SonarModel_Fire)->Arg(kOffice)->Arg(kClutter10k)->Arg(kHospital)->Arg(kBuilding);

// Sonar firings with edge echoes in clutter10k (20,000 wall ends), from 1024 random free poses:
// the ends within the edge range from a PointGrid (A = 0) or every end of the world, which the
// model filters itself (A = 1, the baseline). Both are checked to give the same readings first.
void BM_SonarModel_FireEdges(benchmark::State& state) {
  World w = MakeWorld(kClutter10k);
  w.robots.clear();
  const Simulator sim(w, SimConfig{}, 1);
  const SonarModel model(SonarModelConfig{});
  std::vector<Vec2> ends;
  for (const Wall& wall : w.walls) {
    ends.push_back(wall.segment.a);
    ends.push_back(wall.segment.b);
  }
  const PointGrid index(ends, model.config().edge_range_m);
  Rng pose_rng(3);
  std::vector<Pose2> poses;
  while (poses.size() < 1024) {
    const Pose2 p{pose_rng.Uniform(0.5, w.size_m.x - 0.5), pose_rng.Uniform(0.5, w.size_m.y - 0.5),
                  pose_rng.Uniform(-kPi, kPi)};
    if (!sim.Collides(sim.Footprint(p), -1)) poses.push_back(p);
  }
  auto cast = [&](Vec2 o, Vec2 d, double max_m) { return sim.CastRay(o, d, max_m, -1); };
  std::vector<Vec2> near;
  auto fire = [&](const Pose2& p, bool every_end, Rng& rng) {
    if (every_end) return model.Fire(p, cast, std::span<const Vec2>(ends), rng);
    index.Within(p.position(), &near);
    return model.Fire(p, cast, std::span<const Vec2>(near), rng);
  };
  Rng check_a(4), check_b(4);
  for (const Pose2& p : poses) {
    const SonarMeasurement a = fire(p, false, check_a), b = fire(p, true, check_b);
    if (a.range_m != b.range_m || a.cause != b.cause) {
      state.SkipWithError("the indexed edges give another reading than every edge");
      return;
    }
  }
  const bool every_end = state.range(0) != 0;
  Rng rng(5);
  std::size_t i = 0;
  double sum = 0;
  for (auto _ : state) sum += fire(poses[i++ & 1023], every_end, rng).range_m;
  benchmark::DoNotOptimize(sum);
  state.SetLabel(every_end ? "every edge (baseline)" : "point grid");
  state.counters["firings_per_s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SonarModel_FireEdges)->Arg(0)->Arg(1);

// Closed loop: N robots with the wander controller (10 Hz), 10 ms steps, sonar with the 30 deg
// cone sampled by `rays` rays and the incidence model on (rays = 1, model off: Stage-like), each
// robot's minimum clearance tracked (C = 1, as `sim run` does) or not (C = 0). Robots start at
// random free poses (in the building, enclosed ones: inside its outer wall).
// One iteration = 1 s of simulated time.
void BM_Sim_ClosedLoop(benchmark::State& state) {
  const auto kind = static_cast<WorldKind>(state.range(0));
  const int robots = static_cast<int>(state.range(1));
  const bool stage_like = state.range(2) != 0;
  SimConfig cfg;
  cfg.track_clearance = state.range(3) != 0;
  if (stage_like) {
    cfg.sonar.rays = 1;
    cfg.sonar.incidence_model = false;
  }
  World w = MakeWorld(kind);
  w.robots.clear();
  Simulator sim(w, cfg, 1);
  PlaceRobots(sim, robots, 7, kind == kBuilding);
  if (sim.robot_count() < robots) {
    state.SkipWithError("not enough free space for the robots");
    return;
  }
  std::vector<std::unique_ptr<WanderController>> ctl;
  for (int i = 0; i < robots; ++i) {
    ctl.push_back(std::make_unique<WanderController>(WanderConfig{}, Rng(i + 1)));
  }
  std::vector<LatestRanges> latest(static_cast<std::size_t>(robots), LatestRanges(8));
  const std::uint64_t rays0 = sim.rays_cast(), steps0 = sim.robot_steps();
  double sim_s = 0;
  for (auto _ : state) {
    for (int step = 0; step < 100; ++step) {
      if (step % 10 == 0) {
        for (int i = 0; i < robots; ++i) {
          for (const auto& r : sim.robot(i).TakeRanges()) latest[std::size_t(i)].Add(r);
          SensorSnapshot snap{latest[std::size_t(i)].latest(), sim.robot(i).Odometry(), sim.now()};
          sim.robot(i).Drive(ctl[std::size_t(i)]->Step(snap));
        }
      }
      sim.Step();
    }
    sim_s += 1.0;
  }
  state.SetLabel(std::string(kWorldNames[kind]) +
                 (stage_like ? " stage-like" : " cone5+incidence") +
                 (cfg.track_clearance ? " clearance" : ""));
  int collisions = 0;
  for (int i = 0; i < robots; ++i) collisions += sim.truth(i).collisions;
  state.counters["collisions"] = collisions;
  state.counters["robot_s_per_s"] = benchmark::Counter(sim_s * robots, benchmark::Counter::kIsRate);
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(double(sim.robot_steps() - steps0), benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] =
      benchmark::Counter(double(sim.rays_cast() - rays0), benchmark::Counter::kIsRate);
  state.counters["realtime_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["sim_MB"] = double(sim.MemoryBytes()) / 1e6;
  state.counters["peak_rss_MB"] = double(PeakRssBytes()) / 1e6;
}
BENCHMARK(BM_Sim_ClosedLoop)
    ->ArgsProduct({{kOffice}, {1, 10, 100}, {0}, {0}})
    ->ArgsProduct({{kClutter10k, kHospital}, {1, 10, 100, 1000}, {0}, {0}})
    ->ArgsProduct({{kHospital}, {1, 1000}, {1}, {0}})
    ->ArgsProduct({{kBuilding}, {1, 1000}, {0}, {1, 0}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sv::bench

BENCHMARK_MAIN();
