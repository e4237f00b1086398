// Reading an ARIA map: parse a generated building's 2D-Map text and convert it to a World.

#include <benchmark/benchmark.h>

#include <string>

#include "sonarvision/sim/aria_map.h"

namespace {

/// `rooms` x `rooms` 4 m rooms with 1 m doorways: 4 lines and 60 points (10 cm apart) each.
std::string Building(int rooms) {
  std::string s = "2D-Map\nResolution: 100\nCairn: Dock 2000 2000 0 \"\" ICON \"dock\"\nLINES\n";
  auto line = [&](int x1, int y1, int x2, int y2) {
    s += std::to_string(x1) + " " + std::to_string(y1) + " " + std::to_string(x2) + " " +
         std::to_string(y2) + "\n";
  };
  for (int i = 0; i < rooms; ++i) {
    for (int j = 0; j < rooms; ++j) {
      const int x = i * 4000, y = j * 4000;
      line(x, y, x + 1500, y);
      line(x + 2500, y, x + 4000, y);
      line(x, y, x, y + 1500);
      line(x, y + 2500, x, y + 4000);
    }
  }
  s += "DATA\n";
  for (int i = 0; i < rooms * rooms; ++i) {
    for (int k = 0; k < 60; ++k) {
      s += std::to_string((i / rooms) * 4000 + 3050 + (k % 10) * 100) + " " +
           std::to_string((i % rooms) * 4000 + 3050 + (k / 10) * 100) + "\n";
    }
  }
  return s;
}

/// Arg: rooms per side (19: 1444 lines, 21660 points).
void BM_AriaMapLoad(benchmark::State& state) {
  const std::string text = Building(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const sv::World w = sv::AriaMapToWorld(sv::ParseAriaMap(text, "building.map"), "building");
    benchmark::DoNotOptimize(w.walls.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_AriaMapLoad)->Arg(19)->Arg(60)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
