#include "sonarvision/sim/world_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseWorldYaml(yaml, "w.yaml", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WorldIo, ParsesTheIssueExample) {
  const World w = ParseWorldYaml(
      "size: [20, 2]\nwalls: [{from: [0, 0], to: [20, 0], height: 1.0}]\n", "ex.yaml", ".");
  EXPECT_EQ(w.size_m, (Vec2{20, 2}));
  ASSERT_EQ(w.walls.size(), 1u);
  EXPECT_DOUBLE_EQ(w.walls[0].height_m, 1.0);
  EXPECT_EQ(w.name, "ex");
}

TEST(WorldIo, DoorCutsAGapInItsWall) {
  const World w = ParseWorldYaml(
      "size: [10, 3]\nwalls: [{from: [0, 2], to: [10, 2]}]\ndoors: [{at: [4, 2], width: 0.9}]\n",
      "d.yaml", ".");
  ASSERT_EQ(w.walls.size(), 2u);
  ASSERT_EQ(w.doors.size(), 1u);
  EXPECT_NEAR(w.walls[0].segment.b.x, 3.55, 1e-12);
  EXPECT_NEAR(w.walls[1].segment.a.x, 4.45, 1e-12);
  EXPECT_NEAR(w.doors[0].width_m, 0.9, 1e-12);
}

TEST(WorldIo, BoxesBecomeFourTimedWalls) {
  const World w = ParseWorldYaml(
      "size: [5, 5]\nboxes: [{center: [2, 2], size: [1, 0.5], heading_deg: 90, appear_at_s: 3}]\n",
      "b.yaml", ".");
  ASSERT_EQ(w.boxes.size(), 1u);
  ASSERT_EQ(w.walls.size(), 4u);
  for (const auto& wall : w.walls) {
    EXPECT_EQ(wall.box, 0);
    EXPECT_DOUBLE_EQ(wall.appear_s, 3.0);
  }
}

TEST(WorldIo, LandmarkFacesAwayFromItsWall) {
  const World w = ParseWorldYaml(
      "size: [5, 3]\nwalls: [{from: [0, 2], to: [5, 2]}]\n"
      "landmarks: [{at: [2, 2], facing_deg: -90, spacing: 0.4}]\n",
      "l.yaml", ".");
  ASSERT_EQ(w.landmarks.size(), 1u);
  const Landmark& lm = w.landmarks[0];
  EXPECT_NEAR(lm.facing.y, -1.0, 1e-12);
  // A viewer at y < 2 looking up (+y) sees the left circle at smaller x.
  EXPECT_NEAR(lm.LeftCircle().x, 1.8, 1e-12);
  EXPECT_NEAR(lm.RightCircle().x, 2.2, 1e-12);
}

TEST(WorldIo, ErrorsNameLineColumnAndRule) {
  EXPECT_EQ(ErrorOf("size: [5, 5]\nwalls:\n  - {from: [0, 0], to: [1, 0], hieght: 2}\n"),
            "w.yaml:3:32: walls[0]: unknown key 'hieght' (expected one of: color, from, height, "
            "texture, to)");
  EXPECT_EQ(ErrorOf("size: [5, 5]\ndoors: [{at: [1, 1], width: -0.9}]\n"),
            "w.yaml:2:29: doors[0].width: must be > 0, got -0.9");
  EXPECT_EQ(ErrorOf("size: [5, 5]\nwalls: [{from: [0, 0], to: [5, 0]}]\n"
                    "robots: [{pose: [0.2, 0.1, 0]}]\n"),
            "w.yaml:3:17: robots[0].pose: the robot's start overlaps a wall or box");
  EXPECT_EQ(ErrorOf("size: [5, 5]\nmap: nothere.yaml\n"),
            "w.yaml:2:6: map: file './nothere.yaml' is missing");
  EXPECT_EQ(ErrorOf("size: [5, 5\n"), "w.yaml:2:1: YAML syntax: end of sequence flow not found");
  EXPECT_EQ(ErrorOf("walls: []\n"), "w.yaml:1:1: world: missing key 'size'");
  EXPECT_EQ(ErrorOf("size: [5, .nan]\n"), "w.yaml:1:11: size: must be finite");
  EXPECT_EQ(ErrorOf("size: [5, abc]\n"), "w.yaml:1:11: size: expected a number, got 'abc'");
  EXPECT_EQ(ErrorOf(""), "w.yaml: empty world file");
  EXPECT_EQ(ErrorOf("- 1\n- 2\n"), "w.yaml:1:1: world: expected a mapping");
}

TEST(WorldIo, OverlappingRobotsAreRejected) {
  EXPECT_EQ(ErrorOf("size: [5, 5]\nrobots:\n  - {name: a, pose: [2, 2, 0]}\n"
                    "  - {name: b, pose: [2.3, 2, 0]}\n"),
            "w.yaml:4:21: robots[1].pose: the robot's start overlaps robot 'a'");
}

TEST(WorldIo, BuiltinsLoad) {
  for (const auto& name : BuiltinWorldNames()) {
    const World w = LoadWorld("builtin:" + name);
    EXPECT_FALSE(w.walls.empty()) << name;
    EXPECT_EQ(w.robots.size(), 1u) << name;
  }
  const World c = LoadWorld("builtin:corridor");
  EXPECT_EQ(c.landmarks.size(), 1u);
  ASSERT_EQ(c.doors.size(), 1u);
  EXPECT_NEAR(c.doors[0].width_m, 0.9, 1e-12);
  EXPECT_TRUE(LoadWorld("builtin:corridor-plain").landmarks.empty());
  try {
    LoadWorld("builtin:nope");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        // the simulator's own: the papers' harnesses add theirs (nav/test/nav_worlds_test.cc)
        "--world: unknown built-in world 'nope' (known: corridor, corridor-plain, office)");
  }
}

TEST(WorldIo, RandomWorldsVaryAndAreReproducible) {
  EXPECT_EQ(RandomWorldYaml(7), RandomWorldYaml(7));
  int with_landmark = 0, with_boxes = 0;
  double min_w = 1e9, max_w = 0;
  for (int seed = 1; seed <= 60; ++seed) {
    const World w = LoadWorld("random:" + std::to_string(seed));
    ASSERT_EQ(w.doors.size(), 1u);
    with_landmark += !w.landmarks.empty();
    with_boxes += !w.boxes.empty();
    min_w = std::min(min_w, w.doors[0].width_m);
    max_w = std::max(max_w, w.doors[0].width_m);
  }
  EXPECT_GT(with_landmark, 15);
  EXPECT_LT(with_landmark, 55);
  EXPECT_GT(with_boxes, 10);
  EXPECT_LT(min_w, 0.7);
  EXPECT_GT(max_w, 1.1);
  EXPECT_THROW_WITH(LoadWorld("random:x"), InputError,
                    "--world: 'random:x' needs a whole-number seed");
}

TEST(WorldIo, RosMapIsLoadedWithItsImage) {
  const auto dir = std::filesystem::temp_directory_path() / "sv_world_map_test";
  std::filesystem::create_directories(dir);
  cv::Mat img(50, 100, CV_8UC1, cv::Scalar(254));
  img.row(0).setTo(0);  // top row (high y) occupied
  img.col(99).setTo(0);
  cv::imwrite((dir / "floor.pgm").string(), img);
  std::ofstream(dir / "floor.yaml")
      << "image: floor.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\n"
         "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir / "w.yaml") << "size: [5, 2.5]\nmap: floor.yaml\nrobots: [{pose: [1, 0, 0]}]\n";
  const World w = LoadWorld((dir / "w.yaml").string());
  ASSERT_TRUE(w.grid);
  EXPECT_EQ(w.grid->width(), 100);
  EXPECT_EQ(w.grid->height(), 50);
  EXPECT_TRUE(w.grid->Occupied(10, 49));
  EXPECT_FALSE(w.grid->Occupied(10, 48));
  EXPECT_EQ(w.grid->OccupiedCount(), 149u);
  // A bad key in the map file names the map file's line.
  std::ofstream(dir / "bad.yaml")
      << "image: floor.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfoo: 1\n";
  std::ofstream(dir / "w2.yaml") << "size: [5, 5]\nmap: bad.yaml\n";
  try {
    LoadWorld((dir / "w2.yaml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "bad.yaml").string() + ":4:1: unknown key 'foo'");
  }
  std::ofstream(dir / "noimg.yaml") << "image: gone.png\nresolution: 0.05\norigin: [0, 0, 0]\n";
  std::ofstream(dir / "w3.yaml") << "size: [5, 5]\nmap: noimg.yaml\n";
  try {
    LoadWorld((dir / "w3.yaml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("noimg.yaml:1:8: image: file"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(WorldSpecs, RegisteredFamiliesAndNamesAreLoadedOthersAreFiles) {
  RegisterWorldFamily({"test-ring:", "a square room of side SEED m", [](std::uint64_t side) {
                         const std::string a = std::to_string(side);
                         return "size: [" + a + ", " + a + "]\nwalls:\n  - {from: [0, 0], to: [" +
                                a + ", 0]}\n";
                       }});
  EXPECT_THROW(RegisterWorldFamily({"test-ring:", "", nullptr}), std::logic_error);
  EXPECT_THROW(RegisterWorldFamily({"no-colon", "", nullptr}), std::logic_error);
  const World w = LoadWorld("test-ring:4");
  ASSERT_EQ(w.walls.size(), 1u);
  EXPECT_DOUBLE_EQ(w.walls[0].segment.b.x, 4.0);
  EXPECT_EQ(w.source, "test-ring:4");
  const std::vector<std::string> prefixes = WorldFamilyPrefixes();
  EXPECT_NE(std::find(prefixes.begin(), prefixes.end(), "random:"), prefixes.end());
  EXPECT_NE(std::find(prefixes.begin(), prefixes.end(), "test-ring:"), prefixes.end());
  EXPECT_FALSE(GeneratedWorldYaml("./not:registered.yaml").has_value());
  try {
    LoadWorld("test-ring:four");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--world: 'test-ring:four' needs a whole-number seed, e.g. test-ring:7");
  }
  try {
    LoadWorld("builtin:nowhere");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown built-in world 'nowhere' (known: corridor"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sv
