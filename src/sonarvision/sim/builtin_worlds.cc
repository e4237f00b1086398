#include "sonarvision/sim/builtin_worlds.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <vector>

#include "sonarvision/core/rng.h"
#include "sonarvision/sim/world_io.h"
#include "sonarvision/sim/world_specs.h"

namespace sv {
namespace {

// A 2 m x 20 m corridor. A 0.9 m door in its upper wall near the far end leads into a room,
// and the two-circle landmark is painted on the end wall beside the door, facing down the
// corridor. (The paper's shape-ratio rule, > 0.7, accepts circles seen within about 45 deg of
// face-on, so a landmark that is to be seen 3-4 m ahead must face the approaching robot.)
constexpr const char* kCorridorBase = R"(name: corridor
size: [20, 6]
walls:
  - {from: [0, 0], to: [20, 0], height: 2.0, color: beige}
  - {from: [0, 2], to: [20, 2], height: 2.0, color: beige}
  - {from: [0, 0], to: [0, 2], height: 2.0, color: cream}
  - {from: [20, 0], to: [20, 2], height: 2.0, color: cream}
  - {from: [16, 2], to: [16, 6], height: 2.0, color: cream}
  - {from: [16, 6], to: [20, 6], height: 2.0, color: cream}
  - {from: [20, 6], to: [20, 2], height: 2.0, color: cream}
doors:
  - {at: [18.95, 2], width: 0.9}
robots:
  - {name: r0, model: p3at, pose: [1.0, 1.0, 0]}
)";

constexpr const char* kCorridorLandmark = R"(landmarks:
  - {at: [20, 1.45], facing_deg: 180, radius: 0.1, spacing: 0.3, height: 1.0, color: blue}
)";

// An office floor: a corridor with four rooms on each side, doors, clutter and a landmark.
std::string OfficeYaml() {
  std::ostringstream y;
  y << "name: office\nsize: [24, 14]\nwalls:\n";
  y << "  - {from: [0, 0], to: [24, 0], color: cream}\n";
  y << "  - {from: [0, 14], to: [24, 14], color: cream}\n";
  y << "  - {from: [0, 0], to: [0, 14], color: cream}\n";
  y << "  - {from: [24, 0], to: [24, 14], color: cream}\n";
  y << "  - {from: [0, 6], to: [24, 6], color: beige}\n";
  y << "  - {from: [0, 8], to: [24, 8], color: beige}\n";
  for (int k = 1; k < 4; ++k) {
    y << "  - {from: [" << 6 * k << ", 0], to: [" << 6 * k << ", 6], color: cream}\n";
    y << "  - {from: [" << 6 * k << ", 8], to: [" << 6 * k << ", 14], color: cream}\n";
  }
  y << "doors:\n";
  for (int k = 0; k < 4; ++k) {
    y << "  - {at: [" << 6 * k + 3 << ", 6], width: 0.9}\n";
    y << "  - {at: [" << 6 * k + 3 << ", 8], width: 1.0}\n";
  }
  y << "boxes:\n";
  const double clutter[][5] = {{1.5, 2.0, 0.8, 0.6, 20},  {4.5, 4.0, 0.5, 0.5, 0},
                               {9.0, 1.5, 1.2, 0.6, 0},   {14.5, 3.5, 0.6, 0.6, 45},
                               {20.0, 2.0, 0.8, 0.8, 10}, {2.0, 12.0, 1.0, 0.5, 0},
                               {8.5, 11.0, 0.6, 0.6, 30}, {15.0, 12.5, 1.5, 0.6, 0},
                               {21.5, 10.0, 0.7, 0.7, 0}, {11.0, 6.6, 0.4, 0.4, 0}};
  for (const auto& c : clutter) {
    y << "  - {center: [" << c[0] << ", " << c[1] << "], size: [" << c[2] << ", " << c[3]
      << "], heading_deg: " << c[4] << ", height: 0.7, color: brown}\n";
  }
  y << "landmarks:\n";
  y << "  - {at: [16.0, 8.0], facing_deg: -90, radius: 0.1, spacing: 0.3, height: 1.0}\n";
  y << "robots:\n  - {name: r0, model: p3at, pose: [1.0, 7.0, 0]}\n";
  return y.str();
}

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

namespace {

/// Up to two boxes for a random corridor (length x width, the door at door_x, y shifted by oy),
/// as the YAML list items of `boxes:` ("" if none): clear of the door and of each other, each
/// leaving a passage of at least 0.9 m; some appear during the run.
std::string RandomObstacles(Rng& rng, double length, double width, double door_x, double oy) {
  auto P = [&](double x, double yy) { return "[" + Fmt(x) + ", " + Fmt(yy + oy) + "]"; };
  const int obstacles = static_cast<int>(rng.UniformInt(3));
  std::vector<double> xs;
  std::ostringstream boxes;
  for (int k = 0; k < obstacles; ++k) {
    const double l = rng.Uniform(0.3, 0.6), wd = rng.Uniform(0.3, 0.6);
    const double x = rng.Uniform(3.5, length - 2.5);
    // Keep clear of the door and of other boxes; leave a passage of at least 0.9 m.
    if (std::abs(x - door_x) < 2.0) continue;
    if (std::any_of(xs.begin(), xs.end(), [&](double o) { return std::abs(o - x) < 2.0; }))
      continue;
    const double passage = width - wd;
    if (passage < 0.9 + 0.05) continue;
    const bool near_bottom = rng.Bernoulli(0.5);
    const double free_side = passage - 0.9;
    const double offset = rng.Uniform(0.0, std::min(free_side, width / 2));
    const double cy = near_bottom ? wd / 2 + offset * 0.5 : width - wd / 2 - offset * 0.5;
    const bool sudden = rng.Bernoulli(0.3);
    boxes << "  - {center: " << P(x, cy) << ", size: [" << Fmt(l) << ", " << Fmt(wd)
          << "], height: 0.6, color: brown";
    if (sudden) boxes << ", appear_at_s: " << Fmt(rng.Uniform(2.0, 12.0));
    boxes << "}\n";
    xs.push_back(x);
  }
  return boxes.str();
}

}  // namespace

std::string RandomWorldYaml(std::uint64_t seed) {
  // A corridor of random length and width ending in a wall; a door in one side wall near the
  // end leads into a room; when present, the landmark is on the end wall beside the door,
  // facing down the corridor.
  Rng rng(seed);
  const double length = rng.Uniform(12.0, 20.0);
  const double width = rng.Uniform(1.6, 3.0);
  const bool door_top = rng.Bernoulli(0.5);
  const double door_w = rng.Uniform(0.6, 1.2);
  const double door_x = length - rng.Uniform(0.3, 1.2) - door_w / 2;
  const bool landmark = rng.Bernoulli(0.6);
  const double wall_y = door_top ? width : 0.0;
  const double room_far = door_top ? width + 3.0 : -3.0;

  std::ostringstream y;
  y << "# random world, seed " << seed << "\n";
  y << "name: random-" << seed << "\n";
  // Shift everything up so coordinates stay positive when the room is below the corridor.
  const double oy = door_top ? 0.0 : 3.0;
  auto P = [&](double x, double yy) { return "[" + Fmt(x) + ", " + Fmt(yy + oy) + "]"; };
  y << "size: [" << Fmt(length) << ", " << Fmt(width + 3.0) << "]\n";
  y << "walls:\n";
  y << "  - {from: " << P(0, 0) << ", to: " << P(length, 0) << ", color: beige}\n";
  y << "  - {from: " << P(0, width) << ", to: " << P(length, width) << ", color: beige}\n";
  y << "  - {from: " << P(0, 0) << ", to: " << P(0, width) << ", color: cream}\n";
  y << "  - {from: " << P(length, 0) << ", to: " << P(length, width) << ", color: cream}\n";
  const double rx0 = length - 4.0, rx1 = length;
  y << "  - {from: " << P(rx0, wall_y) << ", to: " << P(rx0, room_far) << ", color: cream}\n";
  y << "  - {from: " << P(rx0, room_far) << ", to: " << P(rx1, room_far) << ", color: cream}\n";
  y << "  - {from: " << P(rx1, room_far) << ", to: " << P(rx1, wall_y) << ", color: cream}\n";
  y << "doors:\n  - {at: " << P(door_x, wall_y) << ", width: " << Fmt(door_w) << "}\n";
  if (landmark) {
    // On the end wall, between the corridor's centre line and the door's side.
    const double ly = door_top ? width - 0.35 - rng.Uniform(0.0, width / 2 - 0.6)
                               : 0.35 + rng.Uniform(0.0, width / 2 - 0.6);
    y << "landmarks:\n  - {at: " << P(length, ly)
      << ", facing_deg: 180, radius: 0.1, spacing: 0.3, height: 1.0}\n";
  }
  const std::string boxes = RandomObstacles(rng, length, width, door_x, oy);
  if (!boxes.empty()) y << "boxes:\n" << boxes;
  y << "robots:\n  - {name: r0, model: p3at, pose: [1.000, " << Fmt(width / 2 + oy) << ", 0]}\n";
  return y.str();
}

namespace {

std::string CorridorPlainYaml() {
  std::string y = kCorridorBase;
  y.replace(0, std::string("name: corridor").size(), "name: corridor-plain");
  return y;
}

}  // namespace

void RegisterSimulatorWorlds() {
  RegisterBuiltinWorld({"corridor", "a 2 m x 20 m corridor, a door near its end, the landmark",
                        [] { return std::string(kCorridorBase) + kCorridorLandmark; }});
  RegisterBuiltinWorld({"corridor-plain", "the corridor without its landmark", CorridorPlainYaml});
  RegisterBuiltinWorld(
      {"office", "a corridor with four rooms on each side, doors and clutter", OfficeYaml});
  RegisterWorldFamily(
      {"random:", "a corridor of random size, door, landmark and obstacles", RandomWorldYaml});
}

}  // namespace sv
