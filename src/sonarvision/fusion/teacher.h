#pragma once
// The rule-based teacher whose commands the fusion MLP learns to imitate (`nav collect`).
// It sees exactly what the network sees at time t (the fixes behind the 12 values) and keeps
// no state, so that a network can in principle reproduce it.
//
// Rules (ranges: the filtered sonar fix, a missing transducer reads as the maximum range;
// echo points on the transducer axes, in the robot frame; path = PathClearance()):
//  1. Landmark seen (detected or predicted): place each circle in the camera frame (depth from
//     its image row and the known height of the circles above the camera, lateral from its
//     column); the door is their midpoint and its axis the line through it along the wall's
//     normal. Follow the axis (a Stanley-type path follower, so the robot arrives square to
//     the wall and centred in the door):
//       w = landmark_gain * (angle of the normal - clamp(atan(axis_gain * offset), +-max_approach))
//     with offset the robot's signed distance from the axis (left positive), plus
//     landmark_repulsion times rule 2's repulsion (things beside the path push it away).
//     Something much nearer than the landmark's wall in the path (path below
//     min(avoid_m, depth - wall_margin_m)) is an obstacle: rule 2's repulsion applies,
//     with 0.3 of the axis steering.
//  2. Otherwise keep to the corridor centre and away from obstacles:
//       w = clamp(centre_gain * (r(+90) - r(-90)), +-centre_max_radps)   (each capped at
//                                                                         side_cap_m)
//     while nothing is ahead, else w = avoid_gain * repulsion,
//     where every echo point ahead (the +-10, +-30, +-50 transducers, weights 1, 0.8, 0.5)
//     nearer than avoid_m pushes away from its side in proportion to (avoid_m - d) / avoid_m.
//     When the path itself closes (path < block_m) the robot goes round: it heads for the
//     most open of the four forward directions (+-10, +-30; a +-50 beam meets walls obliquely
//     and reads open by specular reflection), preferring straight on:
//       score = min(range, gap_cap_m) - gap_turn_cost * |angle|
//               + gap_room_weight * min(room on that side (+-90, +-50), gap_cap_m),
//       w = gap_gain * angle(best);
//     below turn_in_place_m it turns at the full rate toward that side.
// Last, the side guard: no turn toward a +-50 / +-90 reading shorter than side_guard_m (the
// robot goes straight until it has passed what is beside it). The turn is clamped to
// max_turn_radps (door_max_turn_radps while rule 1 follows the door's axis); the forward speed
// is C's rule, not the teacher's.

#include <string>
#include <utility>
#include <vector>

#include "sonarvision/fusion/fusion_processor.h"

namespace sv {

// Defaults: the obstacle-avoidance settings (avoid_m, avoid_gain, block_m, gap_gain,
// max_turn_radps) were chosen by a search over `nav eval --controller teacher` (profile keys
// teacher.*) on worlds nav-obstacle:41..100 and nav-door:41..70, checked on nav-obstacle:101..200;
// gentle early swerves (from 1.8 m, at most 0.4 rad/s) pass a pillar where sharp late ones (from
// 1.3 m, 0.75 rad/s) turned the robot into the corridor wall and back the way it came.
struct TeacherConfig {
  double landmark_gain = 1.5;
  double landmark_repulsion = 0.5;  ///< share of rule 2's repulsion added to the axis steering
  double axis_gain = 1.2;           ///< rad of approach angle per metre off the axis (atan'd)
  double max_approach_rad = 0.4;
  double circle_height_above_camera_m = 0.30;  ///< nav landmark at 0.7 m, camera at 0.4 m
  double centre_gain = 0.3;
  double centre_max_radps = 0.12;
  double side_cap_m = 1.5;
  double avoid_m = 1.8;
  double block_m = 0.6;  ///< a path shorter than this is blocked: go round
  double gap_cap_m = 2.0;
  double gap_turn_cost = 0.6;  ///< metres of range one radian of turning is worth
  double gap_gain = 0.8;
  double gap_room_weight = 1.0;  ///< bonus per metre of room beside (+-90/+-50) on that side
  double avoid_gain = 0.8;
  double turn_in_place_m = 0.25;
  double wall_margin_m = 0.6;
  double side_guard_m = 0.4;  ///< no turn toward a +-50/+-90 reading shorter than this
  double max_turn_radps = 0.4;
  double door_max_turn_radps = 0.75;  ///< the limit while following the door's axis (rule 1)
  void Validate() const;
};

class TeacherPolicy final : public SteeringPolicy {
 public:
  explicit TeacherPolicy(TeacherConfig config = {}, FusionConfig geometry = {});
  double TurnRadps(const FusionInputs& inputs, const RangeFix* ranges,
                   const LandmarkFix* landmark) override;
  std::string name() const override { return "teacher"; }
  const TeacherConfig& config() const { return config_; }

 private:
  // Rules 1 and 2, before the side guard.
  double Steer(const FusionInputs& inputs, const RangeFix* ranges, const LandmarkFix* landmark);
  // Transducer i's range, the maximum when it (or the fix) is missing.
  double Range(const RangeFix* ranges, int i) const;
  // Rule 2's repulsion from the echo points ahead (0 without ranges).
  double Repulsion(const RangeFix* ranges) const;
  // The heading (rad) of the most open forward direction, for going round.
  double MostOpenDirection(const RangeFix* ranges) const;
  // Rule 1: the turn that follows the door's axis, or goes round what is in the way.
  double FollowDoor(const LandmarkFix& landmark, double path, double repulsion,
                    double best_angle) const;

  TeacherConfig config_;
  FusionConfig geometry_;
  std::vector<TransducerPose> ring_;
};

}  // namespace sv
