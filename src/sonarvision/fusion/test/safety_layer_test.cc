#include "sonarvision/fusion/safety_layer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "sonarvision/core/error.h"
#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/fusion/test/fixes.h"

namespace sv {
namespace {

using test::At;
using test::ConstantPolicy;
using test::DoorAhead;
using test::Open;

// A wall met at an angle: only the +50 deg beam hears it, 7 mm beside the path strip, while
// the front-left corner is 6 cm from it. With the corner margin the echo is in the path.
TEST(SafetyLayer, CornerMarginTakesEchoesBesideTheFrontCornersAsInThePath) {
  FusionConfig cfg;
  EXPECT_DOUBLE_EQ(cfg.speed.corner_margin_m, 0.10);  // on by default
  cfg.speed.corner_margin_m = 0.0;                    // off: the lateral margin only
  RangeFix r = Open(0.0);
  r.range_m[1] = 0.262;  // +50 deg transducer at (0.193, 0.119): the point (0.361, 0.320)
  EXPECT_TRUE(std::isinf(PathClearance(r, cfg)));
  cfg.speed.corner_margin_m = 0.08;
  EXPECT_NEAR(PathClearance(r, cfg), 0.193 + 0.262 * std::cos(0.8727) - 0.313, 1e-3);
  cfg.speed.corner_zone_m = 0.02;  // the point is 0.048 m ahead of the front: outside
  EXPECT_TRUE(std::isinf(PathClearance(r, cfg)));
  // The +90 deg beam's points are beside the body's middle, not its corners.
  cfg.speed.corner_zone_m = 0.5;
  RangeFix side = Open(0.0);
  side.range_m[0] = 0.19;  // (0.147, 0.326)
  EXPECT_TRUE(std::isinf(PathClearance(side, cfg)));
}

TEST(SafetyLayer, SafetyRefusesMotionIntoNearThingsWhateverThePolicySays) {
  FusionConfig cfg;
  cfg.speed.stop_m = 0.0;  // a careless speed rule: only the safety layer is left
  cfg.speed.min_mps = 0.3;
  ConstantPolicy left(0.5);
  FusionProcessor c(cfg, &left);
  RangeFix r = Open(0.0);
  r.range_m[3] = 0.12;  // 0.05 m in front of the bumper
  r.range_m[0] = 0.2;   // +90 deg: something beside the front-left corner
  FusionStep s = c.Step(r, std::nullopt, At(0.05));
  EXPECT_TRUE(s.safety_acted);
  EXPECT_EQ(s.command.forward_mps, 0.0);
  EXPECT_EQ(s.command.turn_radps, 0.0);  // the turn toward the corner is refused too
  ConstantPolicy right(-0.5);
  FusionProcessor c2(cfg, &right);
  s = c2.Step(r, std::nullopt, At(0.05));
  EXPECT_EQ(s.command.forward_mps, 0.0);
  EXPECT_DOUBLE_EQ(s.command.turn_radps, -0.5);  // turning away is allowed
  // Without the safety layer the same command goes through.
  cfg.safety.enabled = false;
  FusionProcessor c3(cfg, &left);
  s = c3.Step(r, std::nullopt, At(0.05));
  EXPECT_FALSE(s.safety_acted);
  EXPECT_GT(s.command.forward_mps, 0.0);
}

// An echo 3 cm in front of the bumper, left of the centre line: turning right swings the
// front-left corner forward onto it, which the side test (it refuses turns toward a side with
// something near) does not see; the sweep does.
TEST(SafetyLayer, SweepRefusesATurnThatSwingsTheFrontOntoAnEcho) {
  auto turn = [](double range_m) {
    ConstantPolicy right(-0.5);
    FusionProcessor c({}, &right);
    RangeFix r = Open(0.0);
    r.range_m[2] = range_m;  // +30 deg transducer at (0.227, 0.079)
    return c.Step(r, std::nullopt, At(0.05));
  };
  const FusionStep on = turn(0.135);  // the point (0.344, 0.147)
  EXPECT_EQ(on.command.turn_radps, 0.0);
  EXPECT_TRUE(on.safety_acted);
  EXPECT_DOUBLE_EQ(turn(0.6).command.turn_radps, -0.5);  // farther: clear of the sweep
}

// nav-obstacle:66 with the +10 deg transducer dead: a pillar's corner 1.7 cm before the
// front, left of the centre, between the +50 and +30 deg beams' axes (both hear the pillar,
// 0.199 m and 0.167 m away) and in the dead beam's blind spot. Turning right in place swings
// the front-left corner onto it; on their axes neither echo is in the sweep, their join is.
TEST(SafetyLayer, EchoJoinTakesTheSegmentBetweenTwoNearNeighboursAsSolid) {
  auto turn = [](double join_range_m, double range1_m, double join_gap_m = 0.2) {
    ConstantPolicy right(-0.31);
    FusionConfig cfg;
    cfg.safety.join_range_m = join_range_m;
    cfg.safety.join_gap_m = join_gap_m;
    cfg.safety.escape_after_s = 0.0;
    FusionProcessor c(cfg, &right);
    RangeFix r = Open(0.0);
    r.range_m[1] = range1_m;  // +50 deg transducer at (0.193, 0.119)
    r.range_m[2] = 0.167;     // +30 deg transducer at (0.227, 0.079)
    r.range_m[5] = 1.121;
    return c.Step(r, std::nullopt, At(0.05));
  };
  EXPECT_EQ(FusionConfig{}.safety.join_range_m, 0.3);  // on by default
  EXPECT_EQ(FusionConfig{}.safety.join_gap_m, 0.2);
  const FusionStep on = turn(0.3, 0.199);
  EXPECT_EQ(on.command.turn_radps, 0.0);
  EXPECT_TRUE(on.safety_acted);
  EXPECT_DOUBLE_EQ(turn(0.0, 0.199).command.turn_radps, -0.31);
  // Readings at or beyond the join's range are not joined (the +50 deg one at 0.3 m).
  EXPECT_DOUBLE_EQ(turn(0.3, 0.3).command.turn_radps, -0.31);
  // Nor points farther apart than join_gap_m (these two are 0.12 m apart).
  EXPECT_DOUBLE_EQ(turn(0.3, 0.199, 0.1).command.turn_radps, -0.31);
}

// The sonar hears no jamb edge: the door guard puts the jambs where the landmark says the door
// is and stops before one that is in the path.
TEST(SafetyLayer, DoorGuardStopsBeforeAJambInThePath) {
  auto step = [](double guard_m, double door_lateral_m) {
    ConstantPolicy p(0.0);
    FusionConfig cfg;
    cfg.safety.door_guard_half_width_m = guard_m;
    FusionProcessor c(cfg, &p);
    const double x = 0.30;  // the door's wall 0.30 m ahead of the camera
    const LandmarkFix l = DoorAhead(x, door_lateral_m);
    return c.Step(Open(0.0), l, At(0.05));
  };
  const FusionStep off_centre = step(0.30, 0.2);  // a jamb 0.1 m right of the centre line
  EXPECT_EQ(off_centre.command.forward_mps, 0.0);
  EXPECT_TRUE(off_centre.safety_acted);
  EXPECT_GT(step(0.30, 0.0).command.forward_mps, 0.0);  // centred: both jambs beside the body
  EXPECT_GT(step(0.0, 0.2).command.forward_mps, 0.0);   // guard off
}

// The landmark leaves the camera's view as the robot comes up to its door: the guard keeps
// the jambs it placed, in the odometry frame, and still stops before one in the path; it
// forgets them once they are behind the robot, and not at all with door_memory_s = 0.
TEST(SafetyLayer, DoorGuardRemembersTheJambsAfterTheLandmarkIsLost) {
  auto run = [](double door_memory_s, double travelled_m) {
    ConstantPolicy p(0.0);
    FusionConfig cfg;
    cfg.safety.door_memory_s = door_memory_s;
    FusionProcessor c(cfg, &p);
    const double x = 1.0;  // the door's wall 1 m ahead of the camera, its centre 0.2 m left
    LandmarkFix l = DoorAhead(x, 0.2);
    RangeFix r = Open(0.0);
    r.odometry_pose = Pose2{0.0, 0.0, 0.0};
    const FusionStep seen = c.Step(r, l, At(0.05));
    EXPECT_GT(seen.command.forward_mps, 0.0);  // the jamb 0.1 m right is still 0.8 m off
    r = Open(2.0);
    r.odometry_pose = Pose2{travelled_m, 0.0, 0.0};
    return c.Step(r, std::nullopt, At(2.05));
  };
  const FusionStep near = run(60.0, 0.7);  // the jamb now 0.09 m ahead of the front
  EXPECT_EQ(near.command.forward_mps, 0.0);
  EXPECT_TRUE(near.safety_acted);
  EXPECT_GT(run(0.0, 0.7).command.forward_mps, 0.0);   // no memory: nothing to stop for
  EXPECT_GT(run(60.0, 1.6).command.forward_mps, 0.0);  // both jambs behind the rear
  EXPECT_GT(run(1.0, 0.7).command.forward_mps, 0.0);   // forgotten after 1 s
}

// A late landmark fix (the robot drove 0.7 m since its frame): the guard moves the jambs by
// odometry from the frame's pose to the ranges' pose, and stops before the one now just ahead;
// without the frame's pose it would place them where the frame saw them, 0.8 m ahead.
TEST(SafetyLayer, DoorGuardMovesTheJambsOfALateFixByOdometry) {
  auto step = [](bool with_pose) {
    ConstantPolicy p(0.0);
    FusionConfig cfg;
    cfg.safety.door_memory_s = 0.0;
    FusionProcessor c(cfg, &p);
    const double x = 1.0;  // in the frame: the door's wall 1 m ahead, its centre 0.2 m left
    LandmarkFix l = DoorAhead(x, 0.2);
    if (with_pose) l.odometry_pose = Pose2{0.0, 0.0, 0.0};
    RangeFix r = Open(0.3);
    r.odometry_pose = Pose2{0.7, 0.0, 0.0};
    return c.Step(r, l, At(0.35));
  };
  const FusionStep moved = step(true);
  EXPECT_EQ(moved.command.forward_mps, 0.0);
  EXPECT_TRUE(moved.safety_acted);
  EXPECT_GT(step(false).command.forward_mps, 0.0);
}

// A sonar that hears wall ends: the +30 deg transducer's echo of the left jamb, beside the
// path, would sit on the beam's axis inside it. Explained by the guard's jamb, it is placed in
// the jamb's direction and checked as a jamb: the path stays open. A nearer echo in the same
// direction (the real jamb nearer than the landmark put it) is still stopped for.
TEST(SafetyLayer, JambEchoesArePlacedInTheJambsDirection) {
  auto step = [](double cone_rad, double range_m) {
    ConstantPolicy p(0.0);
    FusionConfig cfg;
    cfg.safety.door_guard_half_width_m = 0.30;
    cfg.safety.jamb_echo_half_angle_rad = cone_rad;
    FusionProcessor c(cfg, &p);
    const double x = 0.35;  // a centred door; its jambs at (0.45, +-0.30) in the robot frame
    const LandmarkFix l = DoorAhead(x, 0.0);
    RangeFix r = Open(0.0);
    r.range_m[2] = range_m;  // +30 deg, at (0.227, 0.079): the left jamb is 0.314 m away
    return c.Step(r, l, At(0.05));
  };
  const FusionStep placed = step(0.30, 0.314);
  EXPECT_TRUE(std::isinf(placed.path_m));
  EXPECT_GT(placed.command.forward_mps, 0.1);
  EXPECT_FALSE(placed.safety_acted);
  const FusionStep on_axis = step(0.0, 0.314);  // off: on the axis, 0.186 m ahead, in the path
  EXPECT_NEAR(on_axis.path_m, 0.227 + 0.314 * std::cos(0.5236) - 0.313, 1e-3);
  EXPECT_LT(on_axis.command.forward_mps, placed.command.forward_mps);
  const FusionStep nearer = step(0.30, 0.20);  // 0.06 m ahead in the jamb's direction
  EXPECT_EQ(nearer.command.forward_mps, 0.0);
  EXPECT_TRUE(nearer.safety_acted);
}

// A jamb just ahead of the front-left corner, beside the path strip: driving on while turning
// left brings the corner onto it (the arc check stops forward motion, the turn stays); turning
// right, or with the check off, the robot drives on.
TEST(SafetyLayer, ArcCheckStopsForwardMotionWhoseArcMeetsAJamb) {
  auto step = [](double w, double arc_reaction_s) {
    ConstantPolicy p(w);
    FusionConfig cfg;
    cfg.safety.door_guard_half_width_m = 0.35;
    cfg.safety.arc_reaction_s = arc_reaction_s;
    FusionProcessor c(cfg, &p);
    const double x = 0.226;  // jambs at (0.326, 0.30) and (0.326, -0.40) in the robot frame
    const LandmarkFix l = DoorAhead(x, -0.05);
    return c.Step(Open(0.0), l, At(0.05));
  };
  const FusionStep left = step(0.5, 0.2);
  EXPECT_EQ(left.command.forward_mps, 0.0);
  EXPECT_DOUBLE_EQ(left.command.turn_radps, 0.5);
  EXPECT_TRUE(left.safety_acted);
  const FusionStep right = step(-0.5, 0.2);
  EXPECT_GT(right.command.forward_mps, 0.1);
  EXPECT_FALSE(right.safety_acted);
  EXPECT_GT(step(0.5, 0.0).command.forward_mps, 0.1);  // the check off
}

// Held still by the safety layer (an echo just before the front stops it, the policy's left
// turn is refused by an echo beside the left front), the robot turns in place away from the
// nearest echo after escape_after_s; never while the policy's own turn is allowed, and not at
// all when the escape is off.
TEST(SafetyLayer, EscapeTurnsAwayFromTheNearestEchoWhenHeldStill) {
  auto run = [](double escape_after_s, double w, double until_s) {
    FusionConfig cfg;
    cfg.safety.escape_after_s = escape_after_s;
    ConstantPolicy p(w);
    FusionProcessor c(cfg, &p);
    RangeFix r = Open(0.0);
    r.range_m[3] = 0.2;  // +10 deg: just before the front, left of the centre line
    r.range_m[0] = 0.2;  // +90 deg: beside the body on the left
    FusionStep s;
    for (double t = 0.0; t <= until_s + 1e-9; t += 0.1) {
      r.stamp = At(t);
      s = c.Step(r, std::nullopt, At(t + 0.02));
    }
    return s;
  };
  const FusionStep early = run(1.0, 0.5, 0.5);  // left refused, not yet escaping
  EXPECT_EQ(early.command, (DriveCommand{0.0, 0.0}));
  EXPECT_TRUE(early.safety_acted);
  const FusionStep escaping = run(1.0, 0.5, 1.5);
  EXPECT_EQ(escaping.command.forward_mps, 0.0);
  EXPECT_LT(escaping.command.turn_radps, -0.3);  // away from the echoes on the left
  EXPECT_TRUE(escaping.safety_acted);
  EXPECT_EQ(run(0.0, 0.5, 1.5).command, (DriveCommand{0.0, 0.0}));  // escape off
  const FusionStep own = run(1.0, -0.2, 1.5);                       // the policy's own turn
  EXPECT_DOUBLE_EQ(own.command.turn_radps, -0.2);
}

// A frame with no landmark whose visual sonar found `points` (robot frame), taken at `pose`.
LandmarkFix FloorFrame(double t, Pose2 pose, std::vector<Vec2> points) {
  LandmarkFix l;
  l.stamp = At(t);
  l.odometry_pose = pose;
  l.floor.scanned = true;
  l.floor.points_m = std::move(points);
  l.floor.camera_x_m = 0.1;
  l.floor.near_depth_m = 1.2;
  l.floor.far_depth_m = 3.0;
  l.floor.half_fov_rad = 0.42;
  return l;
}

TEST(SafetyLayer, FloorMemoryStopsBeforeAJambTheCameraSawAndTheSonarDoesNot) {
  // A jamb's foot seen 1.5 m ahead, 0.2 m right of the centre line; the sonar hears nothing.
  // After 1.1 m it lies 0.09 m before the front, below the camera's view: remembered.
  const Vec2 jamb{1.5, -0.2};
  auto forward_at = [&](double memory_m, const std::vector<LandmarkFix>& frames, Pose2 at,
                        std::optional<LandmarkFix> now_frame = std::nullopt) {
    ConstantPolicy p(0.0);
    FusionConfig cfg;
    cfg.safety.floor_memory_m = memory_m;
    FusionProcessor c(cfg, &p);
    double t = 0.0;
    for (const LandmarkFix& f : frames) {
      t = ToSeconds(f.stamp.time_since_epoch());
      RangeFix r = Open(t);
      r.odometry_pose = *f.odometry_pose;
      c.Step(r, f, At(t + 0.05));
    }
    RangeFix r = Open(t + 0.5);
    r.odometry_pose = at;
    return c.Step(r, now_frame, At(t + 0.55)).command.forward_mps;
  };
  const Pose2 start{0.0, 0.0, 0.0}, near{1.1, 0.0, 0.0};
  const std::vector<LandmarkFix> seen{FloorFrame(0.0, start, {jamb})};
  EXPECT_EQ(FusionConfig{}.safety.floor_memory_m, 4.0);  // on by default
  EXPECT_DOUBLE_EQ(forward_at(4.0, seen, start), 0.4);   // 1.5 m away: cruise
  EXPECT_EQ(forward_at(4.0, seen, near), 0.0);           // held before it
  EXPECT_GT(forward_at(0.0, seen, near), 0.0);           // off: the sonar's open path
  // A later frame from the same place that sees floor there replaces it.
  EXPECT_GT(forward_at(4.0, {seen[0], FloorFrame(0.1, start, {})}, near), 0.0);
  // ... but not one that cannot see it: the jamb 0.4 m ahead of the front is under its view.
  EXPECT_EQ(forward_at(4.0, seen, near, FloorFrame(0.5, near, {})), 0.0);
  // Forgotten after 4 m of driving and turning (turns in place away from it, counted at the
  // half-width per radian: a quarter turn 0.40 m, then half turns 0.79 m each).
  std::vector<LandmarkFix> turns = seen;
  for (int k = 1; k <= 6; ++k)
    turns.push_back(FloorFrame(0.1 * k, {0.0, 0.0, k % 2 ? 1.5708 : -1.5708}, {}));
  EXPECT_GT(forward_at(4.0, turns, near), 0.0);
  turns.pop_back();
  turns.pop_back();  // 2.8 m: still kept
  EXPECT_EQ(forward_at(4.0, turns, near), 0.0);
  // Once the door guard has a door, its jambs decide (the memory is not used).
  LandmarkFix door = DoorAhead(0.5, 0.0);
  door.stamp = At(0.45);
  door.odometry_pose = near;
  EXPECT_GT(forward_at(4.0, seen, near, door), 0.0);
}

}  // namespace
}  // namespace sv
