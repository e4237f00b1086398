#include "sonarvision/sim/aria_map.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseAriaMap(text, "office.map");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string TwoRooms() {
  const char* data = std::getenv("SV_DATA_DIR");  // set by ctest
  return std::string(data != nullptr ? data : "data") + "/maps/two-rooms.map";
}

TEST(AriaMap, ReadsTheSections) {
  const AriaMap m = ParseAriaMap(
      "2D-Map\nResolution: 50\nLINES\n0 0 1000 0\n0 0 0 2000\nDATA\n500 500\n-250 750\n", "m.map");
  ASSERT_EQ(m.lines_m.size(), 2u);
  EXPECT_DOUBLE_EQ(m.lines_m[1].b.y, 2.0);
  ASSERT_EQ(m.points_m.size(), 2u);
  EXPECT_DOUBLE_EQ(m.points_m[1].x, -0.25);
  EXPECT_DOUBLE_EQ(m.resolution_m, 0.05);
}

TEST(AriaMap, TheFixtureBecomesAWorld) {
  const World w = LoadWorld(TwoRooms());
  EXPECT_EQ(w.name, "two-rooms");
  // Content spans -2..8 x -1..4 m; the world adds 1 m around it.
  EXPECT_DOUBLE_EQ(w.size_m.x, 12.0);
  EXPECT_DOUBLE_EQ(w.size_m.y, 7.0);
  // 6 lines of length > 0 and the box's 4 sides; the forbidden line is not a wall.
  EXPECT_EQ(w.walls.size(), 10u);
  EXPECT_DOUBLE_EQ(w.walls[0].segment.a.x, 1.0);
  EXPECT_DOUBLE_EQ(w.walls[0].segment.a.y, 1.0);
  ASSERT_EQ(w.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(w.boxes[0].pose.x_m, 9.0);
  EXPECT_DOUBLE_EQ(w.boxes[0].length_m, 1.0);
  ASSERT_EQ(w.robots.size(), 1u);  // the Dock, not the RobotHome
  EXPECT_DOUBLE_EQ(w.robots[0].start.x_m, 2.0);
  EXPECT_DOUBLE_EQ(w.robots[0].start.y_m, 3.5);
  ASSERT_TRUE(w.grid);
  EXPECT_EQ(w.grid->OccupiedCount(), 5u);  // two of the six points share a cell
  EXPECT_DOUBLE_EQ(w.grid->resolution_m(), 0.1);
}

TEST(AriaMap, GoalsAndForbiddenLinesAreKeptApart) {
  const AriaMap m = ParseAriaMap(
      "2D-Map\nCairn: GoalWithHeading 6500 1500 90 \"\" ICON \"far room\"\n"
      "Cairn: ForbiddenLine 0 0 0 \"\" ICON \"\" 4000 -1000 4000 500\n"
      "Cairn: Sim.Teleporter 0 0 0 \"\" ICON \"x\"\n",
      "m.map");
  const auto goals = AriaGoals(m);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].name, "far room");
  EXPECT_NEAR(goals[0].pose.heading_rad, M_PI / 2, 1e-12);
  const auto forbidden = AriaForbiddenLines(m);
  ASSERT_EQ(forbidden.size(), 1u);
  EXPECT_EQ(AriaMapToWorld(m, "m").walls.size(), 0u);
  ASSERT_EQ(m.notes.size(), 1u);
  EXPECT_EQ(m.notes[0], "line 4: Cairn Sim.Teleporter kept but not used by the simulator");
}

TEST(AriaMap, MalformedLinesAreLocated) {
  EXPECT_EQ(ErrorOf("2D-Map\nLINES\n0 0 1000\n"),
            "office.map:3: LINES: expected 4 numbers (mm), got 3");
  EXPECT_EQ(ErrorOf("2D-Map\nLINES\n0 0 1000 x\n"),
            "office.map:3: LINES: expected 4 numbers (mm), got '0 0 1000 x'");
  EXPECT_EQ(ErrorOf("2D-Map\nDATA\n1 2 3\n"),
            "office.map:3: DATA: expected 2 numbers (mm), got '1 2 3'");
  EXPECT_EQ(ErrorOf("2D-Map\nDATA\n1 1e300\n"),
            "office.map:3: DATA: expected 2 numbers (mm), got '1 1e300'");
  EXPECT_EQ(ErrorOf("P2\n"),
            "office.map:1: header: not an ARIA map (the first line must be '2D-Map')");
  EXPECT_EQ(ErrorOf(""), "office.map: empty map file");
  EXPECT_EQ(ErrorOf("2D-Map\nCairn: Goal 1 2 3 \"\" ICON \"unclosed\n"),
            "office.map:2: Cairn: unclosed quote");
  EXPECT_EQ(ErrorOf("2D-Map\nCairn: Goal 1 x 3 \"\" ICON \"\"\n"),
            "office.map:2: Cairn Goal y: expected a number (mm), got 'x'");
  EXPECT_EQ(ErrorOf("2D-Map\nCairn: Sim.BoxObstacle 1 1 0 \"\" ICON \"\"\n"),
            "office.map:2: Cairn Sim.BoxObstacle: expected the 4 numbers x1 y1 x2 y2 (mm)");
  EXPECT_NE(ErrorOf("2D-Map\nCairn: Goal 1\n").find("office.map:2: Cairn: expected"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("2D-Map\nResolution: -5\n"),
            "office.map:2: Resolution: expected a number of mm > 0");
  EXPECT_EQ(ErrorOf("2D-Map\nwhat is this\n"),
            "office.map:2: header: expected 'Key: value' or LINES/DATA, got 'what is this'");
}

TEST(AriaMap, AMissingFileNamesIt) {
  try {
    LoadWorld("/nonexistent/office.map");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/office.map: cannot open map file");
  }
}

TEST(AriaMap, TheYamlLoadsAsTheSameWallsBoxesAndRobot) {
  const World from_map = LoadWorld(TwoRooms());
  const World from_yaml = ParseWorldYaml(WorldYamlFor(TwoRooms()), "y.yaml", ".");
  ASSERT_EQ(from_yaml.walls.size(), from_map.walls.size());
  for (std::size_t i = 0; i < from_map.walls.size(); ++i) {
    EXPECT_NEAR(from_yaml.walls[i].segment.a.x, from_map.walls[i].segment.a.x, 1e-9) << i;
    EXPECT_NEAR(from_yaml.walls[i].segment.b.y, from_map.walls[i].segment.b.y, 1e-9) << i;
  }
  ASSERT_EQ(from_yaml.boxes.size(), 1u);
  EXPECT_NEAR(from_yaml.boxes[0].pose.y_m, from_map.boxes[0].pose.y_m, 1e-9);
  ASSERT_EQ(from_yaml.robots.size(), 1u);
  EXPECT_NEAR(from_yaml.robots[0].start.x_m, from_map.robots[0].start.x_m, 1e-9);
}

/// A building of `rooms` x `rooms` 4 m rooms: 4 lines per room, 60 points per room, one per 10 cm
/// cell.
std::string Building(int rooms) {
  std::string s = "2D-Map\nResolution: 100\nCairn: Home 2000 2000 0 \"\" ICON \"home\"\nLINES\n";
  for (int i = 0; i < rooms; ++i) {
    for (int j = 0; j < rooms; ++j) {
      const int x = i * 4000, y = j * 4000;
      s += std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(x + 1500) + " " +
           std::to_string(y) + "\n";
      s += std::to_string(x + 2500) + " " + std::to_string(y) + " " + std::to_string(x + 4000) +
           " " + std::to_string(y) + "\n";
      s += std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(x) + " " +
           std::to_string(y + 1500) + "\n";
      s += std::to_string(x) + " " + std::to_string(y + 2500) + " " + std::to_string(x) + " " +
           std::to_string(y + 4000) + "\n";
    }
  }
  s += "DATA\n";
  for (int i = 0; i < rooms; ++i) {
    for (int j = 0; j < rooms; ++j) {
      for (int k = 0; k < 60; ++k) {
        s += std::to_string(i * 4000 + 3050 + (k % 10) * 100) + " " +
             std::to_string(j * 4000 + 3050 + (k / 10) * 100) + "\n";
      }
    }
  }
  return s;
}

TEST(AriaMap, ABuildingOf20000PointsLoadsQuickly) {
  const std::string text = Building(19);  // 361 rooms: 1444 lines, 21660 points
  const auto t0 = std::chrono::steady_clock::now();
  const World w = AriaMapToWorld(ParseAriaMap(text, "building.map"), "building");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(w.walls.size(), 1444u);
  EXPECT_EQ(w.grid->OccupiedCount(), 21660u);
  std::printf("parsed and converted %zu bytes in %.3f s\n", text.size(), s);
  EXPECT_LT(s, 5.0);  // a loose bound for a loaded machine; a quiet one takes a few ms
}

}  // namespace
}  // namespace sv
