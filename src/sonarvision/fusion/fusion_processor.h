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

#include "sonarvision/fusion/fusion_config.h"
#include "sonarvision/fusion/observation.h"
#include "sonarvision/fusion/safety_layer.h"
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
  int safety_interventions() const { return safety_.interventions(); }
  int safety_ticks() const { return safety_.ticks_acted(); }
  int ticks() const { return ticks_; }
  void Reset();
  const FusionConfig& config() const { return config_; }

 private:
  FusionConfig config_;
  SteeringPolicy* policy_;
  // The speed rule's forward speed for the turn `w`, and the free path ahead it used.
  double Speed(const RangeFix* r, const LandmarkFix* l, double w, double* path_m) const;

  InputHistory history_;
  SafetyLayer safety_;
  int ticks_ = 0;
};

}  // namespace sv
