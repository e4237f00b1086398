// The fusion paper's corridor worlds, loaded through their registered specs.

#include "sonarvision/nav/nav_worlds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sonarvision/core/error.h"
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

TEST(NavWorlds, TheDoorWorldsAreBuiltInAndTheFamiliesRegistered) {
  const std::vector<std::string> names = BuiltinWorldNames();
  for (const char* n : {"door", "door-plain", "door-obstacle", "door-fig8", "corridor"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const std::vector<std::string> prefixes = WorldFamilyPrefixes();
  for (const char* p : {"nav-door:", "nav-plain:", "nav-obstacle:"})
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
