#pragma once
// Processor C of the fusion paper: fuses B's ranges and A's landmark into the robot's motion.
//
// Each tick (C's own rate): the fixes older than their age limits count as missing; the 12
// values are encoded and pushed into the t, t-1, t-2 history (observation.h); a steering
// policy (the 37-15-1 MLP, or the rule-based teacher) gives the turn rate; the forward speed
// comes from a fixed rule; a safety layer under it all stops forward motion before a
// collision, whatever the policy says, and counts each time it acted.
//
// Speed rule: path_m = distance from the robot's front to the nearest sonar echo point (on the
// transducer's axis, as ARIA places sonar readings) that lies in the robot's path (within its
// half-width plus lateral_margin_m, or corner_margin_m near the front corners); then
//   v = max_mps * clamp((path_m - stop_m) / (slow_m - stop_m), 0, 1), at least min_mps,
//   times (1 - turn_slowdown * |w| / max_turn_radps), and at most
//   door_min_mps + (max_mps - door_min_mps) * depth / door_slow_m while a landmark (a door)
//   is seen nearer than door_slow_m: the robot threads a narrow door slowly.
// Safety layer: forward motion is refused while path_m < safety stop_path_m (plus the braking
// distance at the current command); a turn toward a side is refused while an echo point on
// that side, ahead of the axle, lies within the body's turning radius (plus turn_margin_m),
// and a turn either way is refused when the body rotated by sweep_rad would cover an echo
// point (a skid-steer robot's rear swings out: turning left near something on the right hits
// it); the door guard's
// jambs, placed from the landmark (and remembered once it is lost), count as echo points, and
// so do points between two adjacent beams' near echoes (echo joins: one thing spans them);
// held still for escape_after_s, the
// robot turns in place away from the nearest echo point; and everything stops while no fresh
// ranges exist (a dead sonar link is never driven through).
//
// Variants: use_sonar = false is the camera-only robot of the paper's discussion (no ranges
// reach the policy, the speed rule or the safety layer; the speed then slows with the
// landmark's depth); use_camera = false is the sonar-only robot.
//
// @code
//   TeacherPolicy teacher({});
//   FusionProcessor c({}, &teacher);
//   FusionStep s = c.Step(range_fix, landmark_fix, clock.Now());
//   robot.Drive(s.command);
// @endcode

#include <optional>
#include <string>
#include <vector>

#include "sonarvision/fusion/observation.h"
#include "sonarvision/robot/robot.h"

namespace sv {

/// Decides the turn rate from what C knows this tick.
class SteeringPolicy {
 public:
  virtual ~SteeringPolicy() = default;
  /// `ranges` / `landmark` are the fresh fixes (null when missing or stale; landmark also null
  /// when not seen); `inputs` the 36 encoded values. Returns rad/s, counter-clockwise positive.
  virtual double TurnRadps(const FusionInputs& inputs, const RangeFix* ranges,
                           const LandmarkFix* landmark) = 0;
  virtual std::string name() const = 0;
};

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
  /// (docs/experiments.md).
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
  /// narrower guard holds the robot at most doors (docs/experiments.md).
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

/// What one tick of C did.
struct FusionStep {
  DriveCommand command;
  double policy_turn_radps = 0.0;
  bool safety_acted = false;
  bool ranges_fresh = false;
  bool landmark_fresh = false;  ///< a fresh fix that sees the landmark
  double path_m = 0.0;          ///< free path ahead (speed rule)
  double label_radps = 0.0;     ///< the labeler's turn, when one was given
  FusionInputs inputs{};
};

/// Distance from the robot's front to the nearest echo point in its path (+inf if none).
double PathClearance(const RangeFix& ranges, const FusionConfig& config);

class FusionProcessor {
 public:
  /// `policy` must outlive the processor.
  FusionProcessor(FusionConfig config, SteeringPolicy* policy);
  /// One tick. `labeler` (e.g. the teacher, for imitation data) is asked for its turn on the
  /// same inputs; `turn_perturbation_radps` is added to the policy's turn before the limits
  /// and the safety layer (exploration noise while collecting data).
  FusionStep Step(const std::optional<RangeFix>& ranges, const std::optional<LandmarkFix>& landmark,
                  TimePoint now, SteeringPolicy* labeler = nullptr,
                  double turn_perturbation_radps = 0.0);
  /// Times the safety layer started acting (a run of consecutive ticks counts once; the
  /// hold before the first fresh ranges is not counted).
  int safety_interventions() const { return interventions_; }
  int safety_ticks() const { return safety_ticks_; }
  int ticks() const { return ticks_; }
  void Reset();
  const FusionConfig& config() const { return config_; }

 private:
  FusionConfig config_;
  SteeringPolicy* policy_;
  // True when driving forward_m along an arc while turning by turn_rad (both may be 0)
  // brings point q (robot frame) within turn_margin_m of the body, or more than 1 cm nearer
  // when it is that close already (sampled along the way).
  bool MotionHits(Vec2 q, double forward_m, double turn_rad) const;
  // True when turning toward `sign` (+1 left, -1 right) by sweep_rad would swing the body onto
  // point q (robot frame); SweepBlocked: onto any of this tick's echo, join or floor points.
  bool SweepHits(Vec2 q, double sign) const;
  bool SweepBlocked(double sign) const;
  // Fills echoes_ with this tick's echo points (robot frame), each on its transducer's axis,
  // except the readings a door-guard jamb explains: those are placed at their range in the
  // jamb's direction and added to `jambs`, to be checked as jambs; and join_echoes_ with the
  // points along each echo join.
  void PlaceEchoes(const RangeFix& r, std::vector<Vec2>* jambs);
  // The lateral offset of the nearest echo or floor point, or of `extra` (the jambs) (0 if
  // none).
  double NearestEchoY(const std::vector<Vec2>& extra) const;
  // Updates the floor memory from a fresh fix's visual-sonar scan (once per frame): the points
  // the scan's view covers are replaced by what it found there.
  void RememberFloor(const LandmarkFix& l);
  // The remembered floor points within floor_range_m, in the robot frame at `pose`.
  void PlaceFloor(const Pose2& pose);
  // The door guard's two jamb points in the robot frame (empty when off or no landmark).
  std::vector<Vec2> Jambs(const LandmarkFix* l) const;
  // Jambs(l), or, when the landmark is lost, the remembered ones (which it updates).
  std::vector<Vec2> DoorJambs(const LandmarkFix* l, const RangeFix& r);

  InputHistory history_;
  std::vector<Vec2> echoes_;       // this tick's echo points (PlaceEchoes)
  std::vector<Vec2> join_echoes_;  // points along the echo joins
  struct FloorPoint {
    Vec2 at_odo;
    double driven_m;  // floor_driven_m_ when it was seen
  };
  std::vector<FloorPoint> floor_memory_;
  std::optional<TimePoint> floor_stamp_;  // the newest frame remembered
  std::optional<Pose2> floor_pose_;       // its odometry pose
  double floor_driven_m_ = 0.0;           // way driven (and turned) over the frames remembered
  std::vector<Vec2> floor_;               // this tick's floor points in use (robot frame)
  struct Door {
    Vec2 left_odo, right_odo;
    TimePoint stamp;
  };
  std::optional<Door> door_;             // the last jambs placed, in the odometry frame
  std::optional<TimePoint> held_since_;  // held still by the safety layer since
  double escape_sign_ = 0.0;             // the escape turn's side (+1 left), 0 none
  bool acting_ = false;
  bool warmed_up_ = false;  // fresh ranges have arrived at least once
  int interventions_ = 0, safety_ticks_ = 0, ticks_ = 0;
};

}  // namespace sv
