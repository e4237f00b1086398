#include "sonarvision/fusion/teacher.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

#include "sonarvision/core/error.h"
#include "sonarvision/sonar/ring.h"

namespace sv {

void TeacherConfig::Validate() const {
  if (!(max_turn_radps > 0)) throw InputError("teacher.max_turn_radps: must be > 0");
  if (!(door_max_turn_radps > 0)) throw InputError("teacher.door_max_turn_radps: must be > 0");
  if (!(block_m > turn_in_place_m && block_m <= avoid_m))
    throw InputError("teacher: need turn_in_place_m < block_m <= avoid_m");
  if (!(avoid_m > turn_in_place_m && turn_in_place_m >= 0))
    throw InputError("teacher: need 0 <= turn_in_place_m < avoid_m");
  if (!(side_cap_m > 0)) throw InputError("teacher.side_cap_m: must be > 0");
}

TeacherPolicy::TeacherPolicy(TeacherConfig config, FusionConfig geometry)
    : config_(config), geometry_(std::move(geometry)) {
  config_.Validate();
  geometry_.Validate();
  ring_ = geometry_.ring.empty() ? Pioneer3AtFrontRing() : geometry_.ring;
}

double TeacherPolicy::TurnRadps(const FusionInputs& inputs, const RangeFix* ranges,
                                const LandmarkFix* landmark) {
  const double w = Steer(inputs, ranges, landmark);
  if (ranges == nullptr) return w;
  // Side guard: never turn toward something close beside the body (the +-50 / +-90 readings);
  // go straight until it is passed.
  auto near = [&](int i) {
    return ranges->valid[static_cast<std::size_t>(i)] &&
           ranges->range_m[static_cast<std::size_t>(i)] < config_.side_guard_m;
  };
  if (w > 0 && (near(0) || near(1))) return 0.0;
  if (w < 0 && (near(6) || near(7))) return 0.0;
  return w;
}

double TeacherPolicy::Range(const RangeFix* ranges, int i) const {
  return ranges && ranges->valid[static_cast<std::size_t>(i)]
             ? ranges->range_m[static_cast<std::size_t>(i)]
             : geometry_.encoding.range_norm_m;
}

double TeacherPolicy::Repulsion(const RangeFix* ranges) const {
  // Every echo point ahead (the +-10, +-30, +-50 transducers) nearer than avoid_m pushes the
  // heading away from its side, more the nearer it is.
  const TeacherConfig& c = config_;
  double repulsion = 0.0;
  if (ranges == nullptr) return repulsion;
  static const double kWeight[kRingTransducers] = {0, 0.5, 0.8, 1.0, 1.0, 0.8, 0.5, 0};
  for (int i = 1; i < kRingTransducers - 1; ++i) {
    if (!ranges->valid[static_cast<std::size_t>(i)]) continue;
    const TransducerPose& t = ring_[static_cast<std::size_t>(i)];
    const Vec2 p = t.position_m + UnitFromAngle(t.heading_rad) * Range(ranges, i);
    const double d = std::max(0.0, p.Norm() - geometry_.half_length_m);
    if (p.x <= 0.0 || d >= c.avoid_m) continue;
    repulsion += (p.y > 0 ? -1.0 : 1.0) * kWeight[i] * (c.avoid_m - d) / c.avoid_m;
  }
  return repulsion;
}

double TeacherPolicy::MostOpenDirection(const RangeFix* ranges) const {
  // The most open of the four forward directions (+-50 would look open wherever a wall meets
  // it obliquely: specular), preferring straight on (score = min(range, gap_cap_m) -
  // gap_turn_cost * |angle| + the room beside); the choice moves with the readings, no state
  // is kept.
  const TeacherConfig& c = config_;
  double best_angle = 0.0, best_score = -1e9;
  for (int i = 2; i < kRingTransducers - 2; ++i) {
    const double a = ring_[static_cast<std::size_t>(i)].heading_rad;
    // The +-90 and +-50 readings on the side of the direction say how much room there is
    // beside the obstacle (the beam itself may read open by specular reflection).
    const double room = a > 0 ? std::min(Range(ranges, 0), Range(ranges, 1))
                              : std::min(Range(ranges, 6), Range(ranges, 7));
    const double score = std::min(Range(ranges, i), c.gap_cap_m) - c.gap_turn_cost * std::abs(a) +
                         c.gap_room_weight * std::min(room, c.gap_cap_m);
    if (score > best_score) best_score = score, best_angle = a;
  }
  return best_angle;
}

double TeacherPolicy::FollowDoor(const LandmarkFix& landmark, double path, double repulsion,
                                 double best_angle) const {
  const TeacherConfig& c = config_;
  // Circles in the camera frame (x ahead, y left).
  auto place = [&](Vec2 uv) {
    const double x = c.circle_height_above_camera_m / std::max(-uv.y, 1e-3);
    return Vec2{x, -uv.x * x};
  };
  const Vec2 L = place(landmark.left_uv), R = place(landmark.right_uv);
  const Vec2 mid = (L + R) * 0.5;
  Vec2 along = R - L;
  const double len = along.Norm();
  Vec2 normal{1.0, 0.0};
  if (len > 1e-6) {
    along = along * (1.0 / len);
    normal = {-along.y, along.x};  // left-to-right turned a quarter left: into the wall
    if (normal.x < 0) normal = normal * -1.0;
  }
  // Follow the door's axis (the line through the door along its normal): steer to the axis
  // direction, minus an approach angle that grows with the offset from the axis.
  const double offset = normal.y * mid.x - normal.x * mid.y;  // > 0: left of the axis
  const double approach =
      std::clamp(std::atan(c.axis_gain * offset), -c.max_approach_rad, c.max_approach_rad);
  const double steer = c.landmark_gain * (std::atan2(normal.y, normal.x) - approach);
  const double depth = std::max(0.0, mid.x);
  // Only what is much nearer than the landmark's wall is an obstacle.
  if (path >= std::min(c.avoid_m, depth - c.wall_margin_m))
    return std::clamp(steer + c.landmark_repulsion * c.avoid_gain * repulsion,
                      -c.door_max_turn_radps, c.door_max_turn_radps);
  const double side = best_angle >= 0 ? 1.0 : -1.0;
  if (path < c.turn_in_place_m) return side * c.max_turn_radps;
  return std::clamp(c.gap_gain * best_angle + 0.3 * steer, -c.max_turn_radps, c.max_turn_radps);
}

double TeacherPolicy::Steer(const FusionInputs&, const RangeFix* ranges,
                            const LandmarkFix* landmark) {
  const TeacherConfig& c = config_;
  const double path = ranges ? PathClearance(*ranges, geometry_) : geometry_.encoding.range_norm_m;
  const double repulsion = Repulsion(ranges);
  // Going round when the path closes (path < block_m).
  const bool blocked = path < c.block_m;
  const double best_angle = MostOpenDirection(ranges);
  if (landmark != nullptr) return FollowDoor(*landmark, path, repulsion, best_angle);
  const double side = best_angle >= 0 ? 1.0 : -1.0;
  const double left = std::min(Range(ranges, 0), c.side_cap_m);
  const double right = std::min(Range(ranges, 7), c.side_cap_m);
  if (path < c.turn_in_place_m) return side * c.max_turn_radps;
  // Centring only while nothing is ahead: an obstacle in the middle of the corridor would
  // otherwise pull the robot back into it.
  double w = std::clamp(c.centre_gain * (left - right), -c.centre_max_radps, c.centre_max_radps);
  if (blocked) {
    w = c.gap_gain * best_angle;
  } else if (repulsion != 0.0) {
    w = c.avoid_gain * repulsion;
  }
  return std::clamp(w, -c.max_turn_radps, c.max_turn_radps);
}

}  // namespace sv
