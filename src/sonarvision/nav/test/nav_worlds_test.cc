// The fusion paper's corridor worlds, loaded through their registered specs.

#include "sonarvision/nav/nav_worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sonarvision/core/error.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

TEST(NavWorlds, KindsShareOneLayoutPerSeedAndTheLandmarkFlanksTheDoor) {
  RegisterNavWorlds();
  const NavLayout d = MakeNavLayout(NavWorldKind::kDoor, 9);
  const NavLayout p = MakeNavLayout(NavWorldKind::kPlain, 9);
  const NavLayout o = MakeNavLayout(NavWorldKind::kObstacle, 9);
  EXPECT_EQ(d.length_m, p.length_m);
  EXPECT_EQ(d.door_y_m, o.door_y_m);
  EXPECT_EQ(d.start.y_m, p.start.y_m);
  EXPECT_TRUE(d.landmark);
  EXPECT_FALSE(p.landmark);
  EXPECT_TRUE(o.obstacle);
  EXPECT_GE(std::abs(d.door_y_m - d.CentreLineY()), 0.25 - 1e-9);  // off the centre line
  EXPECT_GT(d.door_width_m, 0.505);
  const World w = LoadWorld("nav-door:9");
  ASSERT_EQ(w.doors.size(), 1u);
  ASSERT_EQ(w.landmarks.size(), 1u);
  EXPECT_NEAR(w.doors[0].center.x, d.length_m, 1e-3);
  EXPECT_NEAR(w.landmarks[0].center.y, w.doors[0].center.y, 1e-3);
  const World obstacle = LoadWorld("nav-obstacle:9");
  ASSERT_EQ(obstacle.boxes.size(), 4u);  // one pillar of four turned boxes
  EXPECT_GT(obstacle.boxes[0].appear_s, 0.0);
  EXPECT_EQ(WorldYamlFor("nav-plain:9"), WorldYamlFor("nav-plain:9"));
  EXPECT_NE(WorldYamlFor("nav-plain:9"), WorldYamlFor("nav-plain:10"));
  try {
    LoadWorld("nav-door:x");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--world: 'nav-door:x' needs a whole-number seed, e.g. nav-door:7");
  }
}

// Whether point p lies inside box b (turned by its heading).
bool Inside(const NavBox& b, Vec2 p) {
  const double a = b.heading_deg * M_PI / 180, dx = p.x - b.center.x, dy = p.y - b.center.y;
  const double u = std::cos(a) * dx + std::sin(a) * dy, v = -std::sin(a) * dx + std::cos(a) * dy;
  return std::abs(u) <= b.size_x_m / 2 && std::abs(v) <= b.size_y_m / 2;
}

TEST(NavWorlds, TrapsBlockTheLineToTheDoorAndLeaveAWayRound) {
  RegisterNavWorlds();
  int kinds[4] = {0, 0, 0, 0};
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE(seed);
    const NavLayout t = MakeNavLayout(NavWorldKind::kTrap, seed);
    const NavLayout d = MakeNavLayout(NavWorldKind::kDoor, seed);
    EXPECT_EQ(t.door_y_m, d.door_y_m);  // the door world's layout, plus the trap
    ASSERT_NE(t.trap, NavTrap::kNone);
    ++kinds[static_cast<int>(t.trap)];
    // Some box stands on the straight line from the start to the door.
    bool blocked = false;
    for (double f = 0.0; f <= 1.0; f += 0.002) {
      const Vec2 p{t.start.x_m + f * (t.length_m - t.start.x_m),
                   t.start.y_m + f * (t.door_y_m - t.start.y_m)};
      for (const NavBox& b : t.trap_boxes) blocked = blocked || Inside(b, p);
    }
    EXPECT_TRUE(blocked) << ToString(t.trap);
    // A lane of 0.8 m along one side wall, free of every box, at every x.
    const double y0 = t.y0_m, y1 = t.y0_m + t.width_m;
    bool low_free = true, high_free = true;
    for (double x = 0; x < t.length_m; x += 0.02) {
      for (double y = 0; y < 0.8; y += 0.02) {
        for (const NavBox& b : t.trap_boxes) {
          low_free = low_free && !Inside(b, {x, y0 + y});
          high_free = high_free && !Inside(b, {x, y1 - y});
        }
      }
    }
    EXPECT_TRUE(low_free || high_free) << ToString(t.trap);
    EXPECT_EQ(LoadWorld("nav-trap:" + std::to_string(seed)).boxes.size(), t.trap_boxes.size());
  }
  EXPECT_EQ(kinds[0], 0);
  for (int k = 1; k < 4; ++k) EXPECT_GT(kinds[k], 0) << "trap kind " << k << " never drawn";
  EXPECT_EQ(ParseScenarios("trap"), std::vector<NavWorldKind>{NavWorldKind::kTrap});
  EXPECT_EQ(ParseScenarios("all").size(), 3u);
}

TEST(NavWorlds, TheDoorWorldsAreBuiltInAndTheFamiliesRegistered) {
  const std::vector<std::string> names = BuiltinWorldNames();
  for (const char* n : {"door", "door-plain", "door-obstacle", "door-fig8", "corridor"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const std::vector<std::string> prefixes = WorldFamilyPrefixes();
  for (const char* p : {"nav-door:", "nav-plain:", "nav-obstacle:", "nav-trap:"})
    EXPECT_NE(std::find(prefixes.begin(), prefixes.end(), p), prefixes.end()) << p;
  EXPECT_EQ(WorldYamlFor("builtin:door"), NavWorldYaml(MakeNavLayout(NavWorldKind::kDoor, 0)));
  try {
    LoadWorld("builtin:nope");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--world: unknown built-in world 'nope' (known: corridor, corridor-plain, door, "
                 "door-fig8, door-obstacle, door-plain, office)");
  }
}

}  // namespace
}  // namespace sv
