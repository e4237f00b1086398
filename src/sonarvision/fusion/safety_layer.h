#pragma once
// Processor C's safety layer: under the steering policy and the speed rule, it refuses the
// motion that would bring the robot onto something, whatever the policy says, and counts each
// time it acted (docs/architecture.md, "The fusion controller in one tick").
//
// Each tick it places the points it works with, in the robot frame: the sonar's echo points (each
// on its transducer's axis, or in a door-guard jamb's direction when the jamb explains it), the
// door guard's two jambs placed from the landmark (kept by odometry once it is lost), the points
// along each echo join, and the floor memory's points (processor A's visual sonar, kept by
// odometry) while no door is known. Then it refuses forward motion whose path or arc meets one,
// turns whose sweep would swing the body onto one, and, held still long enough, turns in place
// away from the nearest. Everything stops while no fresh ranges exist.
//
// @code
//   SafetyLayer safety(config);
//   safety.Place(ranges, landmark, raw_landmark, now);   // every tick (the speed rule reads
//   echoes()) bool acted = safety.Guard(ranges, v, w, now, &command);
// @endcode

#include <optional>
#include <vector>

#include "sonarvision/fusion/fusion_config.h"
#include "sonarvision/fusion/observation.h"

namespace sv {

/// How far ahead of the robot's front point p (robot frame) lies when it is in the path of
/// config's body -- within the half-width plus the lateral margin, or the corner margin near
/// the front corners -- and +inf when it is not (m).
double AheadInPath(Vec2 p, const FusionConfig& config);

class SafetyLayer {
 public:
  /// `config` is C's (its safety, speed-rule margins and body size are used).
  explicit SafetyLayer(FusionConfig config);
  /// Places this tick's points from the fresh fixes `ranges` and `landmark` (null when stale or
  /// missing; `landmark` also null when not seen) and A's newest fix `raw` (for the floor
  /// memory, seen or not).
  void Place(const RangeFix* ranges, const LandmarkFix* landmark,
             const std::optional<LandmarkFix>& raw, TimePoint now);
  /// This tick's echo points (robot frame), for the speed rule.
  const std::vector<Vec2>& echoes() const { return echoes_; }
  /// Refuses in `command` what the points forbid, given the speed rule's speed `v` and the
  /// policy's turn `w` (rad/s); turns in place when held still long enough. Returns whether it
  /// acted this tick (counted as an intervention when the last tick did not).
  bool Guard(const RangeFix* ranges, double v, double w, TimePoint now, DriveCommand* command);
  int interventions() const { return interventions_; }
  int ticks_acted() const { return ticks_acted_; }
  void Reset();

 private:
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
  // jamb's direction and added to jambs_, to be checked as jambs; and join_echoes_ with the
  // points along each echo join.
  void PlaceEchoes(const RangeFix& r);
  // The lateral offset of the nearest echo, jamb or floor point (0 if none).
  double NearestEchoY() const;
  // Updates the floor memory from a fresh fix's visual-sonar scan (once per frame): the points
  // the scan's view covers are replaced by what it found there.
  void RememberFloor(const LandmarkFix& l);
  // The remembered floor points within floor_range_m, in the robot frame at `pose`.
  void PlaceFloor(const Pose2& pose);
  // The door guard's two jamb points in the robot frame (empty when off or no landmark).
  std::vector<Vec2> Jambs(const LandmarkFix* l) const;
  // Jambs(l), or, when the landmark is lost, the remembered ones (which it updates).
  std::vector<Vec2> DoorJambs(const LandmarkFix* l, const RangeFix& r);
  // The parts of Guard: forward motion into the path (the echoes, joins, floor points and
  // jambs, with the braking distance), turns toward a near side or whose sweep meets a point,
  // forward motion whose arc meets one, and the escape once held still.
  bool StopBeforeThePath(double v, DriveCommand* command) const;
  bool RefuseTurns(double w, DriveCommand* command);
  bool CheckTheArc(DriveCommand* command) const;
  void Escape(double v, double w, TimePoint now, DriveCommand* command);

  FusionConfig config_;
  std::vector<Vec2> echoes_;       // this tick's echo points (PlaceEchoes)
  std::vector<Vec2> join_echoes_;  // points along the echo joins
  std::vector<Vec2> jambs_;        // the door guard's jambs and the echoes they explain
  std::vector<Vec2> floor_;        // this tick's floor points in use (robot frame)
  bool left_blocked_ = false, right_blocked_ = false;  // something within the turning radius
  struct FloorPoint {
    Vec2 at_odo;
    double driven_m;  // floor_driven_m_ when it was seen
  };
  std::vector<FloorPoint> floor_memory_;
  std::optional<TimePoint> floor_stamp_;  // the newest frame remembered
  std::optional<Pose2> floor_pose_;       // its odometry pose
  double floor_driven_m_ = 0.0;           // way driven (and turned) over the frames remembered
  struct Door {
    Vec2 left_odo, right_odo;
    TimePoint stamp;
  };
  std::optional<Door> door_;             // the last jambs placed, in the odometry frame
  std::optional<TimePoint> held_since_;  // held still by the safety layer since
  double escape_sign_ = 0.0;             // the escape turn's side (+1 left), 0 none
  bool acting_ = false;
  bool warmed_up_ = false;  // fresh ranges have arrived at least once
  int interventions_ = 0, ticks_acted_ = 0;
};

}  // namespace sv
