#include "sonarvision/sim/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

World Parse(const std::string& y) { return ParseWorldYaml(y, "t.yaml", "."); }

// A red wall 3 m ahead of the camera (robot at x = 0.9, camera 0.1 m further forward).
const char* kWall =
    "size: [10, 10]\nwalls: [{from: [4, -5], to: [4, 5], height: 1.2, color: '#c80000'}]\n";

bool IsRedWall(const std::uint8_t* p) { return p[2] > 100 && p[1] < 40 && p[0] < 40; }

TEST(Camera, WallEdgesAreWhereTheGeometrySaysThey) {
  const World w = Parse(kWall);
  const CameraConfig cc;
  const CameraRenderer cam(w, cc);
  ImageBgr img;
  const Pose2 pose{0.9, 0.0, 0.0};
  cam.Render(pose, 0.0, {}, &img);
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);
  // Centre column: the wall spans z in [0, 1.2] at 3 m; rows from the pinhole model.
  const double f = cc.focal_px(), cy = cc.cy(), d = 3.0;
  const double k = std::hypot(f, 0.5);  // column 160's ray is half a pixel off the axis
  const double top = cy + k * (cc.height_m - 1.2) / d, bottom = cy + k * cc.height_m / d;
  const int u = 160;
  EXPECT_TRUE(IsRedWall(img.pixel(u, static_cast<int>(std::ceil(top + 0.5)))));
  EXPECT_FALSE(IsRedWall(img.pixel(u, static_cast<int>(std::floor(top - 1.0)))));
  EXPECT_TRUE(IsRedWall(img.pixel(u, static_cast<int>(std::floor(bottom - 1.0)))));
  EXPECT_FALSE(IsRedWall(img.pixel(u, static_cast<int>(std::ceil(bottom + 0.5)))));
  // Project() agrees: the wall's foot straight ahead lands on that row.
  const auto foot = cam.Project(pose, {4.0, 0.0, 0.0});
  ASSERT_TRUE(foot);
  EXPECT_NEAR(foot->y, cy + f * cc.height_m / d, 1e-9);
  EXPECT_NEAR(foot->x, 160.0, 1e-9);
  EXPECT_NEAR(cam.HorizonRow(), 120.0, 1e-12);
}

TEST(Camera, BoxesOccludeAndAppearOnTime) {
  const World w = Parse(std::string(kWall) +
                        "boxes: [{center: [2.5, 0], size: [0.4, 0.4], height: 0.6, color: green,"
                        " appear_at_s: 2}]\n");
  const CameraRenderer cam(w, CameraConfig{});
  const Pose2 pose{0.9, 0.0, 0.0};
  const auto c = cam.Project(pose, {2.3, 0.0, 0.45});  // on the box's front face
  ASSERT_TRUE(c);
  ImageBgr before, after;
  cam.Render(pose, 1.0, {}, &before);
  cam.Render(pose, 2.0, {}, &after);
  const auto* pb = before.pixel(int(c->x), int(c->y));
  const auto* pa = after.pixel(int(c->x), int(c->y));
  EXPECT_TRUE(IsRedWall(pb));
  EXPECT_GT(pa[1], 100);  // green box in front of the wall
  EXPECT_LT(pa[2], 60);
  // The wall behind, above the box, is still seen.
  const auto above = cam.Project(pose, {4.0, 0.0, 1.1});
  EXPECT_TRUE(IsRedWall(after.pixel(int(above->x), int(above->y))));
  // Visible(): a point on the wall right behind the box is hidden, one above it is not.
  EXPECT_FALSE(cam.Visible(pose, 2.0, {}, {4.0, 0.0, 0.3}));
  EXPECT_TRUE(cam.Visible(pose, 1.0, {}, {4.0, 0.0, 0.3}));
  EXPECT_TRUE(cam.Visible(pose, 2.0, {}, {4.0, 0.0, 1.1}));
}

TEST(Camera, LowBoxShowsItsTopAndOtherRobotsAreDrawn) {
  const World w =
      Parse(std::string(kWall) +
            "boxes: [{center: [2.5, 0], size: [1.0, 1.0], height: 0.2, color: green}]\n");
  const CameraRenderer cam(w, CameraConfig{});
  const Pose2 pose{0.9, 0.0, 0.0};
  ImageBgr img;
  cam.Render(pose, 0.0, {}, &img);
  const auto top = cam.Project(pose, {2.6, 0.0, 0.2});  // on the top face
  const auto* p = img.pixel(int(top->x), int(top->y));
  EXPECT_GT(p[1], 100);
  EXPECT_LT(p[2], 60);
  ImageBgr with_robot;
  cam.Render(pose, 0.0, {{3.4, 0.0, 0.0}}, &with_robot);
  const auto r = cam.Project(pose, {3.4 - 0.313, 0.0, 0.22});  // front face of the other robot
  const auto* q = with_robot.pixel(int(r->x), int(r->y));
  EXPECT_GT(q[2], 100);  // dark red robot, darker than the wall
  EXPECT_LT(q[2], 170);
}

TEST(Camera, PitchedCameraMatchesTheLevelOneWhereItShould) {
  const World w = LoadWorld("builtin:corridor");
  CameraConfig tiny;
  tiny.pitch = Angle::Degrees(1e-7);  // the per-pixel path, practically level
  const CameraRenderer level(w, CameraConfig{}), pitched(w, tiny);
  ImageBgr a, b;
  const Pose2 pose{15.0, 1.0, 0.1};
  level.Render(pose, 0.0, {}, &a);
  pitched.Render(pose, 0.0, {}, &b);
  int same = 0;
  for (std::size_t i = 0; i < a.data.size(); i += 3) {
    same +=
        a.data[i] == b.data[i] && a.data[i + 1] == b.data[i + 1] && a.data[i + 2] == b.data[i + 2];
  }
  EXPECT_GT(same, static_cast<int>(0.98 * a.data.size() / 3));
  // Looking up 10 degrees moves the horizon down the image by f tan(10 deg).
  CameraConfig up;
  up.pitch = Angle::Degrees(10);
  const CameraRenderer cam_up(w, up);
  EXPECT_NEAR(cam_up.HorizonRow(), 120.0 + up.focal_px() * std::tan(Angle::Degrees(10).radians()),
              1e-9);
  const auto p = cam_up.Project({15.0, 1.0, 0.0}, {19.9, 1.0, up.height_m});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->y, cam_up.HorizonRow(), 1e-9);
  // And the rendered image agrees: the end wall's foot moves down with the horizon.
  ImageBgr c;
  cam_up.Render({15.0, 1.0, 0.0}, 0.0, {}, &c);
  const auto foot = cam_up.Project({15.0, 1.0, 0.0}, {20.0, 1.0, 0.0});
  const auto* above = c.pixel(160, static_cast<int>(foot->y) - 2);
  const auto* below = c.pixel(160, static_cast<int>(foot->y) + 2);
  EXPECT_GT(above[0] + above[1] + above[2],
            below[0] + below[1] + below[2] + 60);  // wall over floor
}

TEST(Camera, EffectsAreSeededAndDoWhatTheySay) {
  const World w = Parse(kWall);
  const CameraRenderer cam(w, CameraConfig{});
  ImageBgr base;
  cam.Render({0.9, 0, 0}, 0.0, {}, &base);
  ImageBgr dark = base;
  Rng r0(1);
  cam.ApplyEffects({0.5, 0.0, 0}, r0, &dark);
  EXPECT_NEAR(dark.data[1000], base.data[1000] * 0.5, 0.51);
  ImageBgr n1 = base, n2 = base;
  Rng a(7), b(7);
  cam.ApplyEffects({1.0, 8.0, 0}, a, &n1);
  cam.ApplyEffects({1.0, 8.0, 0}, b, &n2);
  EXPECT_EQ(n1.data, n2.data);
  double sum2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < base.data.size(); ++i) {
    if (base.data[i] < 30 || base.data[i] > 225) continue;  // away from clipping
    const double e = double(n1.data[i]) - base.data[i];
    sum2 += e * e;
    ++n;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 8.0, 0.5);
  ImageEffects bad;
  bad.motion_blur_px = -1;
  EXPECT_THROW_WITH(cam.ApplyEffects(bad, a, &n1), InputError,
                    "--blur: must be in [0, 100] pixels");
}

TEST(Camera, ValidatesItsConfig) {
  CameraConfig c;
  c.hfov = Angle::Degrees(0.5);
  try {
    CameraRenderer cam(LoadWorld("builtin:corridor"), c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "camera: hfov: must be in (1, 170) deg");
  }
}

}  // namespace
}  // namespace sv
