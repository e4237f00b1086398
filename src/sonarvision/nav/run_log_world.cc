#include "sonarvision/nav/run_log_world.h"

namespace sv {
namespace {

LogColor Color(const Rgb& c) { return {c.r, c.g, c.b}; }

}  // namespace

RunLogScene RunLogSceneFor(const World& w, const CameraConfig& camera) {
  RunLogScene s;
  s.name = w.name;
  for (const Wall& wall : w.walls) {
    if (wall.box >= 0) continue;
    s.walls.push_back({wall.segment.a, wall.segment.b, wall.height_m, Color(wall.color)});
  }
  for (const Box& box : w.boxes)
    s.blocks.push_back({box.pose, box.length_m, box.width_m, box.height_m, Color(box.color)});
  for (const Landmark& lm : w.landmarks)
    for (const Vec2 c : {lm.LeftCircle(), lm.RightCircle()})
      s.discs.push_back({c, lm.facing, lm.height_m, lm.radius_m, Color(lm.color)});
  RunLogRig& r = s.rig;
  r.camera_forward_m = camera.forward_m;
  r.camera_height_m = camera.height_m;
  r.camera_pitch_rad = camera.pitch.radians();
  r.image_width = camera.width;
  r.image_height = camera.height;
  r.focal_px = camera.focal_px();
  r.cx_px = camera.cx();
  r.cy_px = camera.cy();
  return s;
}

void LogRobotZero(RunOptions* opt, RunLog* log, Simulator& sim) {
  opt->on_range = [log](int i, const RangeReading& r) {
    if (i == 0) log->Range(ToSeconds(r.stamp), r);
  };
  opt->on_command = [log, &sim](int i, const DriveCommand& c) {
    if (i != 0) return;
    log->Step(ToSeconds(sim.now()), c, sim.truth(0).pose, sim.robot(0).Odometry());
  };
}

}  // namespace sv
