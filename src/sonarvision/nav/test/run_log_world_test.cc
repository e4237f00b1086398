// A simulator World as a run log's scene.

#include "sonarvision/nav/run_log_world.h"

#include <gtest/gtest.h>

#include "sonarvision/nav/nav_worlds.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

TEST(RunLogSceneFor, WallsBoxesAndLandmarkCirclesWithTheCamerasIntrinsics) {
  World w = LoadNavWorld("builtin:door");
  Box box;
  box.pose = {2.0, 1.0, 0.5};
  box.color = {10, 20, 30};
  Wall side;  // one of the box's own walls
  side.segment = {{1.5, 0.5}, {2.5, 0.5}};
  side.box = static_cast<int>(w.boxes.size());
  w.walls.push_back(side);
  w.boxes.push_back(box);
  std::size_t own_walls = 0;
  for (const Wall& wall : w.walls) own_walls += wall.box < 0;
  CameraConfig cam;
  cam.width = 640;
  cam.height = 480;
  const RunLogScene s = RunLogSceneFor(w, cam);
  EXPECT_EQ(s.name, w.name);
  EXPECT_EQ(s.walls.size(), own_walls);  // a box's walls are drawn as the box
  ASSERT_EQ(s.blocks.size(), w.boxes.size());
  EXPECT_EQ(s.blocks.back().color.g, 20);
  EXPECT_DOUBLE_EQ(s.blocks.back().pose.heading_rad, 0.5);
  ASSERT_EQ(s.discs.size(), 2 * w.landmarks.size());
  ASSERT_FALSE(w.landmarks.empty());
  EXPECT_DOUBLE_EQ(s.discs[0].center.x, w.landmarks[0].LeftCircle().x);
  EXPECT_DOUBLE_EQ(s.rig.focal_px, cam.focal_px());
  EXPECT_DOUBLE_EQ(s.rig.cx_px, 320.0);
  EXPECT_EQ(s.rig.sonars.size(), 8u);
}

}  // namespace
}  // namespace sv
