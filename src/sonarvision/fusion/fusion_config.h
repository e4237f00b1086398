#pragma once
// Processor C's configuration (fusion_processor.h): the speed rule, the safety layer, the input
// encoding, the fixes' age limits and the robot's body. Every field is a key of the controller
// profile (profile.h), which documents them one line each.

#include <vector>

#include "sonarvision/core/time.h"
#include "sonarvision/fusion/observation.h"
#include "sonarvision/robot/robot.h"

namespace sv {

struct SpeedRule {
  double max_mps = 0.4;
  double min_mps = 0.06;
  double stop_m = 0.15;
  double slow_m = 1.2;
  double turn_slowdown = 0.6;
  double max_turn_radps = 0.75;
  double lateral_margin_m = 0.06;
  /// Echo points near the front corners (from half_length_m - 0.05 to corner_zone_m ahead of
  /// the front) count as in the path up to corner_margin_m beside the body: a wall met at an
  /// angle is heard only by the side beams, beside the path, until a corner is at it. At most
  /// lateral_margin_m: off. The default 0.10 m was chosen on nav-obstacle:1..200
  /// (docs/results.md, "without the corner margin").
  double corner_margin_m = 0.10;
  double corner_zone_m = 0.5;
  double door_slow_m = 2.0;
  double door_min_mps = 0.15;
  void Validate() const;
};

struct SafetyConfig {
  bool enabled = true;
  double stop_path_m = 0.10;  ///< refuse forward motion when the path is shorter than this
  double decel_mps2 = 0.6;    ///< braking distance v^2 / (2 a) is added
  double turn_margin_m = 0.03;
  double sweep_rad = 0.15;  ///< the turn checked ahead: the body rotated by this much
  /// Door guard (profile key safety.door_guard_m): > 0 takes the landmark's door to be W either
  /// side of its centre, on the line through the two circles, and treats its jambs as echo points
  /// (the sonar hears no jamb edge); 0 switches it off. The default 0.35 m is the narrowest
  /// door of the navigation worlds (0.70 m): with the jambs remembered (door_memory_s) a
  /// narrower guard holds the robot at most doors.
  double door_guard_half_width_m = 0.35;
  double camera_forward_m = 0.10;  ///< where the landmark fixes are measured from
  /// The door guard keeps the last jambs it placed in the odometry frame (from fixes that
  /// carry an odometry pose) for this long after the landmark is lost -- it leaves the
  /// camera's view as the robot enters the door, or A's prediction ends while the robot is
  /// held -- until both are behind the robot's rear or farther than door_memory_range_m.
  /// 0: the guard works only while the landmark is seen.
  double door_memory_s = 60.0;
  double door_memory_range_m = 3.0;
  /// Escape: after this long held still (forward refused, and no turn the policy asks for
  /// allowed), turn in place at escape_turn_radps away from the nearest echo point, to a side
  /// whose sweep is clear. 0 switches it off.
  double escape_after_s = 1.0;
  double escape_turn_radps = 0.4;
  /// Arc check: forward motion while turning is refused when the body, driven along the
  /// command's arc for arc_reaction_s and then braked at decel_mps2 (still turning), would
  /// come within turn_margin_m of an echo, join, floor or jamb point (or nearer to one
  /// already that close). The straight path is the speed rule's. 0 switches it off.
  double arc_reaction_s = 0.2;
  /// Jamb echoes: a reading whose transducer has a door-guard jamb inside this half-angle of
  /// its axis, at the reading's range within jamb_echo_tolerance_m, is taken to be that jamb's
  /// echo: it is placed at its range in the jamb's direction and checked as a jamb (a sonar
  /// that hears wall ends otherwise reads a door's jambs, on the beam's axis, as something in
  /// its opening). 0 switches it off.
  double jamb_echo_half_angle_rad = 0.30;
  double jamb_echo_tolerance_m = 0.15;
  /// Echo joins: two adjacent transducers' readings both shorter than join_range_m, placed on
  /// their axes at most join_gap_m apart, come from one thing between them (a pillar's corner
  /// the beam between them, a dead or silent one, misses): the forward stop, the sweep and the
  /// arc check also take the segment between the two points as solid. 0: off.
  double join_range_m = 0.3;
  double join_gap_m = 0.2;
  /// Floor memory (controllers with a camera): the feet A's visual sonar finds (walls, jambs,
  /// pillars standing on the floor, LandmarkFix::floor) are kept in the odometry frame until a
  /// newer frame looks at their place again or the robot has driven floor_memory_m since (its
  /// odometry drifts with the way driven, turns counted at half_width_m per radian), and
  /// while no door is known the forward stop, the sweep and the arc check take those within
  /// floor_range_m of the robot's centre as solid. The camera sees the floor only from about
  /// 1.2 m on; what it saw there is what the robot meets later, in the sonar's blind spots: a
  /// jamb beside an unmarked door, a wall met at an angle that mirrors the beams away. 0: off.
  double floor_memory_m = 4.0;
  double floor_range_m = 1.5;
  void Validate() const;
};

struct FusionConfig {
  SpeedRule speed;
  SafetyConfig safety;
  EncodingConfig encoding;
  Duration max_range_age = std::chrono::milliseconds(700);
  Duration max_landmark_age = std::chrono::milliseconds(600);
  std::vector<TransducerPose> ring;  ///< empty: the Pioneer 3-AT front ring
  double half_length_m = 0.313, half_width_m = 0.2525;
  bool use_sonar = true;
  bool use_camera = true;
  void Validate() const;
};

}  // namespace sv
