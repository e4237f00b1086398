#include "sonarvision/fusion/safety_layer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sonarvision/sonar/ring.h"

namespace sv {
namespace {

const std::vector<TransducerPose>& Ring(const FusionConfig& c) {
  static const std::vector<TransducerPose> kRing = Pioneer3AtFrontRing();
  return c.ring.empty() ? kRing : c.ring;
}

}  // namespace

double AheadInPath(Vec2 p, const FusionConfig& c) {
  const SpeedRule& sp = c.speed;
  if (p.x <= 0.0) return std::numeric_limits<double>::infinity();
  const double ahead_m = p.x - c.half_length_m;
  const bool corner = ahead_m >= -0.05 && ahead_m <= sp.corner_zone_m;
  const double margin_m =
      corner ? std::max(sp.lateral_margin_m, sp.corner_margin_m) : sp.lateral_margin_m;
  if (std::abs(p.y) > c.half_width_m + margin_m) return std::numeric_limits<double>::infinity();
  return std::max(0.0, ahead_m);
}

SafetyLayer::SafetyLayer(FusionConfig config) : config_(std::move(config)) {}

void SafetyLayer::Reset() {
  echoes_.clear();
  join_echoes_.clear();
  jambs_.clear();
  floor_memory_.clear();
  floor_stamp_.reset();
  floor_pose_.reset();
  floor_driven_m_ = 0.0;
  floor_.clear();
  door_.reset();
  held_since_.reset();
  escape_sign_ = 0.0;
  acting_ = false;
  warmed_up_ = false;
  interventions_ = ticks_acted_ = 0;
}

void SafetyLayer::Place(const RangeFix* r, const LandmarkFix* l,
                        const std::optional<LandmarkFix>& raw, TimePoint now) {
  // The door guard's jambs (with the safety layer), and the echo points C works with: each
  // reading on its transducer's axis, or, when a jamb explains it, among the jambs.
  const bool guarded = config_.safety.enabled && config_.use_sonar && r != nullptr;
  jambs_ = guarded ? DoorJambs(l, *r) : std::vector<Vec2>{};
  const bool door_known = !jambs_.empty();
  echoes_.clear();
  join_echoes_.clear();
  if (r != nullptr) PlaceEchoes(*r);
  floor_.clear();
  if (guarded && config_.use_camera && config_.safety.floor_memory_m > 0) {
    if (raw && raw->floor.scanned && raw->odometry_pose &&
        now - raw->stamp <= config_.max_landmark_age)
      RememberFloor(*raw);
    if (!door_known && r->odometry_pose) PlaceFloor(*r->odometry_pose);
  }
}

bool SafetyLayer::Guard(const RangeFix* r, double v, double w, TimePoint now,
                        DriveCommand* command) {
  bool act = false;
  if (r == nullptr) {
    act = command->forward_mps != 0.0 || command->turn_radps != 0.0;
    *command = {0.0, 0.0};
  } else {
    act = StopBeforeThePath(v, command);
    act = RefuseTurns(w, command) || act;
    act = CheckTheArc(command) || act;
    Escape(v, w, now, command);
  }
  if (r != nullptr) warmed_up_ = true;
  // Before the first fresh ranges (the sonar warming up) the robot is held still but
  // nothing is counted: only stops after the sensors came up are interventions.
  if (!warmed_up_) act = false;
  if (act) {
    ++ticks_acted_;
    if (!acting_) ++interventions_;
  }
  acting_ = act;
  return act;
}

bool SafetyLayer::StopBeforeThePath(double v, DriveCommand* command) const {
  const double brake = v * v / (2 * config_.safety.decel_mps2);
  double path_m = std::numeric_limits<double>::infinity();
  for (const Vec2& p : echoes_) path_m = std::min(path_m, AheadInPath(p, config_));
  for (const Vec2& p : join_echoes_) path_m = std::min(path_m, AheadInPath(p, config_));
  for (const Vec2& p : floor_) path_m = std::min(path_m, AheadInPath(p, config_));
  bool act = false;
  if (v > 0 && path_m < config_.safety.stop_path_m + brake) {
    act = true;
    command->forward_mps = 0.0;
  }
  for (const Vec2& j : jambs_) {
    const bool in_path =
        j.x > 0 && std::abs(j.y) <= config_.half_width_m + config_.safety.turn_margin_m;
    if (in_path && v > 0 && j.x - config_.half_length_m < config_.safety.stop_path_m + brake) {
      act = true;
      command->forward_mps = 0.0;
    }
  }
  return act;
}

bool SafetyLayer::RefuseTurns(double w, DriveCommand* command) {
  // The body's corners sweep a circle when it turns.
  const double reach =
      std::hypot(config_.half_length_m, config_.half_width_m) + config_.safety.turn_margin_m;
  left_blocked_ = right_blocked_ = false;
  for (const Vec2& p : echoes_) {
    if (p.x <= 0.0 || p.Norm() > reach) continue;
    (p.y > 0 ? left_blocked_ : right_blocked_) = true;
  }
  bool act = false;
  if ((w > 0 && left_blocked_) || (w < 0 && right_blocked_)) {
    act = true;
    command->turn_radps = 0.0;
  }
  for (const Vec2& j : jambs_) {
    if (command->turn_radps != 0.0 && SweepHits(j, w > 0 ? 1.0 : -1.0)) {
      act = true;
      command->turn_radps = 0.0;
    }
  }
  if (command->turn_radps != 0.0 && SweepBlocked(w > 0 ? 1.0 : -1.0)) {
    act = true;
    command->turn_radps = 0.0;
  }
  return act;
}

bool SafetyLayer::CheckTheArc(DriveCommand* command) const {
  // Once the turn is settled (a refused turn leaves the straight path).
  if (!(command->forward_mps > 0 && command->turn_radps != 0.0 &&
        config_.safety.arc_reaction_s > 0))
    return false;
  const double v0 = command->forward_mps, w0 = command->turn_radps;
  const double react = config_.safety.arc_reaction_s, decel = config_.safety.decel_mps2;
  const double forward_m = v0 * react + v0 * v0 / (2 * decel);
  const double turn_rad = w0 * (react + v0 / decel);
  bool hit = false;
  auto check = [&](Vec2 q) { hit = hit || MotionHits(q, forward_m, turn_rad); };
  for (const Vec2& j : jambs_) check(j);
  for (const Vec2& p : echoes_) check(p);
  for (const Vec2& p : join_echoes_) check(p);
  for (const Vec2& p : floor_) check(p);
  if (hit) command->forward_mps = 0.0;
  return hit;
}

void SafetyLayer::Escape(double v, double w, TimePoint now, DriveCommand* command) {
  // Held with neither forward motion nor a turn for escape_after_s, turn in place away from
  // the nearest echo point, to a side whose sweep is clear. (The speed rule's own stop
  // counts: an echo within stop_m ahead and the turn refused.)
  const SafetyConfig& sc = config_.safety;
  const bool held =
      (v > 0 || w != 0.0) && command->forward_mps == 0.0 && command->turn_radps == 0.0;
  if (!held || sc.escape_after_s <= 0) {
    held_since_.reset();
  } else if (!held_since_) {
    held_since_ = now;
  }
  const bool escape = held_since_ && now - *held_since_ >= FromSeconds(sc.escape_after_s);
  if (!held) escape_sign_ = 0.0;
  if (!escape) return;
  auto clear = [&](double sign) {
    if (sign > 0 ? left_blocked_ : right_blocked_) return false;
    for (const Vec2& j : jambs_)
      if (SweepHits(j, sign)) return false;
    return !SweepBlocked(sign);
  };
  if (escape_sign_ == 0.0 || !clear(escape_sign_)) {
    const double away = NearestEchoY() > 0 ? -1.0 : 1.0;
    escape_sign_ = clear(away) ? away : clear(-away) ? -away : 0.0;
  }
  command->turn_radps = escape_sign_ * sc.escape_turn_radps;
}

void SafetyLayer::RememberFloor(const LandmarkFix& l) {
  if (floor_stamp_ && l.stamp <= *floor_stamp_) return;
  floor_stamp_ = l.stamp;
  const Pose2& pose = *l.odometry_pose;
  if (floor_pose_) {
    floor_driven_m_ +=
        (pose.position() - floor_pose_->position()).Norm() +
        config_.half_width_m * std::abs(WrapAngle(pose.heading_rad - floor_pose_->heading_rad));
  }
  floor_pose_ = pose;
  // What this frame looked at again replaces what was remembered there (0.03 rad in from the
  // view's sides, where a column may just miss a point).
  std::erase_if(floor_memory_, [&](const FloorPoint& m) {
    return l.floor.Covers(pose.InverseTransform(m.at_odo), 0.03);
  });
  for (const Vec2& p : l.floor.points_m)
    floor_memory_.push_back({pose.Transform(p), floor_driven_m_});
  const double keep = config_.safety.floor_memory_m;
  const double far = l.floor.far_depth_m + l.floor.camera_x_m + 0.5;
  std::erase_if(floor_memory_, [&](const FloorPoint& m) {
    return floor_driven_m_ - m.driven_m > keep || (m.at_odo - pose.position()).Norm() > far;
  });
}

void SafetyLayer::PlaceFloor(const Pose2& pose) {
  const double reach = config_.safety.floor_range_m;
  for (const FloorPoint& m : floor_memory_) {
    const Vec2 q = pose.InverseTransform(m.at_odo);
    if (q.Norm() <= reach) floor_.push_back(q);
  }
}

std::vector<Vec2> SafetyLayer::Jambs(const LandmarkFix* l) const {
  const double half = config_.safety.door_guard_half_width_m;
  if (half <= 0 || l == nullptr || !(l->depth_m > 0)) return {};
  const auto [xl, xr] = l->CircleDepthsM();
  const double f = config_.safety.camera_forward_m;
  const Vec2 L{xl + f, -l->left_uv.x * xl}, R{xr + f, -l->right_uv.x * xr};
  Vec2 along = R - L;
  const double len = along.Norm();
  if (!(len > 1e-6)) return {};
  along = along * (1.0 / len);
  const Vec2 mid = (L + R) * 0.5;
  return {mid - along * half, mid + along * half};
}

std::vector<Vec2> SafetyLayer::DoorJambs(const LandmarkFix* l, const RangeFix& r) {
  std::vector<Vec2> j = Jambs(l);
  // The fix describes the frame's moment; A's latency (and a late frame) has moved the robot
  // since. With both poses known the jambs are moved to the ranges' pose by odometry.
  if (!j.empty() && l->odometry_pose && r.odometry_pose) {
    for (Vec2& p : j) p = r.odometry_pose->InverseTransform(l->odometry_pose->Transform(p));
  }
  const double keep_s = config_.safety.door_memory_s;
  if (keep_s <= 0 || !r.odometry_pose) return j;
  const Pose2& pose = *r.odometry_pose;
  if (!j.empty()) {
    door_ = Door{pose.Transform(j[0]), pose.Transform(j[1]), r.stamp};
    return j;
  }
  if (!door_) return j;
  const Vec2 a = pose.InverseTransform(door_->left_odo),
             b = pose.InverseTransform(door_->right_odo);
  const double rear = -config_.half_length_m - config_.safety.turn_margin_m;
  const double far = config_.safety.door_memory_range_m;
  if (r.stamp - door_->stamp > FromSeconds(keep_s) || (a.x < rear && b.x < rear) ||
      std::min(a.Norm(), b.Norm()) > far) {
    door_.reset();
    return j;
  }
  return {a, b};
}

void SafetyLayer::PlaceEchoes(const RangeFix& r) {
  const std::vector<TransducerPose>& ring = Ring(config_);
  const double cone = config_.safety.jamb_echo_half_angle_rad;
  const double tol = config_.safety.jamb_echo_tolerance_m;
  std::array<std::optional<Vec2>, kRingTransducers> near_axis;  // for the echo joins
  for (int i = 0; i < kRingTransducers; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (!r.valid[u] || !std::isfinite(r.range_m[u])) continue;
    const TransducerPose& t = ring[u];
    Vec2 p = t.position_m + UnitFromAngle(t.heading_rad) * r.range_m[u];
    // A jamb inside this transducer's cone at the echo's range explains it (a wall end echoes
    // whatever the incidence): the echo is placed at its range in the jamb's direction and
    // checked as a jamb. On the axis, a jamb beside the door's opening would read as something
    // in it; the range is the sonar's, which the landmark's estimate of the jamb may miss.
    const std::size_t guard_jambs = jambs_.size();
    std::optional<Vec2> at_jamb;
    double best = tol;
    for (std::size_t k = 0; k < guard_jambs && cone > 0; ++k) {
      const Vec2 d = jambs_[k] - t.position_m;
      const double bearing = std::atan2(d.y, d.x);
      const double err = std::abs(d.Norm() - r.range_m[u]);
      if (std::abs(WrapAngle(bearing - t.heading_rad)) <= cone && err <= best) {
        best = err;
        at_jamb = t.position_m + UnitFromAngle(bearing) * r.range_m[u];
      }
    }
    if (at_jamb) {
      jambs_.push_back(*at_jamb);
      continue;
    }
    echoes_.push_back(p);
    if (r.range_m[u] < config_.safety.join_range_m) near_axis[u] = p;
  }
  // The echo joins, between neighbours in the ring's order (+90 deg .. -90 deg).
  for (std::size_t i = 0; i + 1 < near_axis.size(); ++i) {
    if (!near_axis[i] || !near_axis[i + 1]) continue;
    const Vec2 a = *near_axis[i], b = *near_axis[i + 1];
    if ((b - a).Norm() > config_.safety.join_gap_m) continue;
    for (double f : {0.25, 0.5, 0.75}) join_echoes_.push_back(a + (b - a) * f);
  }
}

double SafetyLayer::NearestEchoY() const {
  double best = std::numeric_limits<double>::infinity(), y = 0.0;
  auto take = [&](Vec2 p) {
    if (p.Norm() < best) {
      best = p.Norm();
      y = p.y;
    }
  };
  for (const Vec2& p : echoes_) take(p);
  for (const Vec2& p : jambs_) take(p);
  for (const Vec2& p : floor_) take(p);
  return y;
}

bool SafetyLayer::MotionHits(Vec2 q, double forward_m, double turn_rad) const {
  // How far q is outside the body (negative inside), as the larger of the two axis gaps.
  auto excess = [&](Vec2 p) {
    return std::max(std::abs(p.x) - config_.half_length_m, std::abs(p.y) - config_.half_width_m);
  };
  const double margin = config_.safety.turn_margin_m;
  // Beyond the body's corners (with the margin on both axes) plus the way driven, nothing can
  // be reached.
  const double reach = std::hypot(config_.half_length_m + margin, config_.half_width_m + margin) +
                       std::abs(forward_m);
  if (q.x * q.x + q.y * q.y > reach * reach) return false;
  const double start = excess(q);
  constexpr int kSteps = 6;
  for (int k = 1; k <= kSteps; ++k) {
    const double f = static_cast<double>(k) / kSteps;
    const double phi = turn_rad * f, s = forward_m * f;
    // The robot's position after arc length s with heading change phi (a straight line
    // when phi is 0); a point fixed in the world moves by the inverse motion in its frame.
    const Vec2 at = std::abs(phi) < 1e-9
                        ? Vec2{s, 0.0}
                        : Vec2{s * std::sin(phi) / phi, s * (1 - std::cos(phi)) / phi};
    const double e = excess(Rotate(q - at, -phi));
    if (e <= margin && e < start - 0.01) return true;
  }
  return false;
}

bool SafetyLayer::SweepHits(Vec2 q, double sign) const {
  return MotionHits(q, 0.0, sign * config_.safety.sweep_rad);
}

bool SafetyLayer::SweepBlocked(double sign) const {
  auto hits = [&](Vec2 q) { return SweepHits(q, sign); };
  bool blocked = false;
  for (const Vec2& p : echoes_) blocked = blocked || hits(p);
  for (const Vec2& p : join_echoes_) blocked = blocked || hits(p);
  for (const Vec2& p : floor_) blocked = blocked || hits(p);
  return blocked;
}

}  // namespace sv
