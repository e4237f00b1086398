#include "sonarvision/fusion/fusion_processor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sonarvision/core/error.h"
#include "sonarvision/sonar/ring.h"

namespace sv {

void SpeedRule::Validate() const {
  if (!(max_mps > 0 && max_mps <= 2.0)) throw InputError("speed.max_mps: must be in (0, 2]");
  if (!(min_mps >= 0 && min_mps <= max_mps)) throw InputError("speed.min_mps: 0..max_mps");
  if (!(stop_m >= 0 && slow_m > stop_m)) throw InputError("speed: need 0 <= stop_m < slow_m");
  if (!(turn_slowdown >= 0 && turn_slowdown < 1)) throw InputError("speed.turn_slowdown: [0,1)");
  if (!(max_turn_radps > 0)) throw InputError("speed.max_turn_radps: must be > 0");
  if (!(lateral_margin_m >= 0)) throw InputError("speed.lateral_margin_m: must be >= 0");
  if (!(corner_margin_m >= 0)) throw InputError("speed.corner_margin_m: must be >= 0");
  if (!(corner_zone_m >= 0)) throw InputError("speed.corner_zone_m: must be >= 0");
  if (!(door_slow_m > 0)) throw InputError("speed.door_slow_m: must be > 0");
  if (!(door_min_mps > 0 && door_min_mps <= max_mps))
    throw InputError("speed.door_min_mps: must be in (0, max_mps]");
}

void SafetyConfig::Validate() const {
  if (!(stop_path_m >= 0)) throw InputError("safety.stop_path_m: must be >= 0");
  if (!(turn_margin_m >= 0)) throw InputError("safety.turn_margin_m: must be >= 0");
  if (!(decel_mps2 > 0)) throw InputError("safety.decel_mps2: must be > 0");
  if (!(sweep_rad > 0 && sweep_rad < 1.0)) throw InputError("safety.sweep_rad: must be in (0, 1)");
  if (!(escape_after_s >= 0)) throw InputError("safety.escape_after_s: must be >= 0");
  if (!(escape_turn_radps > 0)) throw InputError("safety.escape_turn_radps: must be > 0");
  if (!(arc_reaction_s >= 0)) throw InputError("safety.arc_reaction_s: must be >= 0");
  if (!(jamb_echo_half_angle_rad >= 0 && jamb_echo_half_angle_rad < 1.6))
    throw InputError("safety.jamb_echo_cone_rad: must be in [0, 1.6)");
  if (!(jamb_echo_tolerance_m >= 0)) throw InputError("safety.jamb_echo_tolerance_m: must be >= 0");
  if (!(join_range_m >= 0)) throw InputError("safety.join_echoes_m: must be >= 0");
  if (!(floor_memory_m >= 0)) throw InputError("safety.floor_memory_m: must be >= 0");
  if (!(floor_range_m > 0)) throw InputError("safety.floor_range_m: must be > 0");
  if (!(join_gap_m >= 0)) throw InputError("safety.join_gap_m: must be >= 0");
  if (!(door_memory_s >= 0)) throw InputError("safety.door_memory_s: must be >= 0");
  if (!(door_memory_range_m > 0)) throw InputError("safety.door_memory_range_m: must be > 0");
  if (!(door_guard_half_width_m >= 0)) throw InputError("safety.door_guard_m: must be >= 0");
}

void FusionConfig::Validate() const {
  speed.Validate();
  safety.Validate();
  encoding.Validate();
  if (max_range_age <= Duration::zero()) throw InputError("fusion.max_range_age: must be > 0");
  if (max_landmark_age <= Duration::zero())
    throw InputError("fusion.max_landmark_age: must be > 0");
  if (!ring.empty() && ring.size() != kRingTransducers)
    throw InputError("fusion.ring: needs exactly 8 transducers");
  if (!(half_length_m > 0 && half_width_m > 0)) throw InputError("fusion: robot size must be > 0");
}

namespace {

const std::vector<TransducerPose>& Ring(const FusionConfig& c) {
  static const std::vector<TransducerPose> kRing = Pioneer3AtFrontRing();
  return c.ring.empty() ? kRing : c.ring;
}

// Echo points of the valid readings, in the robot frame, on each transducer's axis.
template <typename F>
void ForEchoPoints(const RangeFix& ranges, const FusionConfig& c, F&& f) {
  const std::vector<TransducerPose>& ring = Ring(c);
  for (int i = 0; i < kRingTransducers; ++i) {
    if (!ranges.valid[static_cast<std::size_t>(i)]) continue;
    const double r = ranges.range_m[static_cast<std::size_t>(i)];
    if (!std::isfinite(r)) continue;
    const TransducerPose& t = ring[static_cast<std::size_t>(i)];
    f(t.position_m + UnitFromAngle(t.heading_rad) * r);
  }
}

}  // namespace

namespace {

// How far ahead of the robot's front point p (robot frame) lies when it is in the path --
// within the half-width plus the lateral margin, or the corner margin near the front
// corners -- and +inf when it is not.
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

}  // namespace

double PathClearance(const RangeFix& ranges, const FusionConfig& c) {
  double best = std::numeric_limits<double>::infinity();
  ForEchoPoints(ranges, c, [&](Vec2 p) { best = std::min(best, AheadInPath(p, c)); });
  return best;
}

FusionProcessor::FusionProcessor(FusionConfig config, SteeringPolicy* policy)
    : config_(std::move(config)), policy_(policy) {
  config_.Validate();
  if (policy_ == nullptr) throw InputError("fusion: no steering policy");
}

void FusionProcessor::Reset() {
  history_.Clear();
  echoes_.clear();
  join_echoes_.clear();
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
  interventions_ = safety_ticks_ = ticks_ = 0;
}

FusionStep FusionProcessor::Step(const std::optional<RangeFix>& ranges,
                                 const std::optional<LandmarkFix>& landmark, TimePoint now,
                                 SteeringPolicy* labeler, double turn_perturbation_radps) {
  ++ticks_;
  FusionStep s;
  const RangeFix* r = config_.use_sonar && ranges && now - ranges->stamp <= config_.max_range_age &&
                              ranges->valid_count() > 0
                          ? &*ranges
                          : nullptr;
  const LandmarkFix* l = config_.use_camera && landmark && landmark->seen() &&
                                 now - landmark->stamp <= config_.max_landmark_age
                             ? &*landmark
                             : nullptr;
  s.ranges_fresh = r != nullptr;
  s.landmark_fresh = l != nullptr;
  history_.Push(Encode(r, l, config_.encoding));
  s.inputs = history_.inputs();
  const SpeedRule& sp = config_.speed;
  double w = policy_->TurnRadps(s.inputs, r, l);
  if (!std::isfinite(w)) w = 0.0;
  s.policy_turn_radps = w;
  if (labeler != nullptr) s.label_radps = labeler->TurnRadps(s.inputs, r, l);
  if (std::isfinite(turn_perturbation_radps)) w += turn_perturbation_radps;
  w = std::clamp(w, -sp.max_turn_radps, sp.max_turn_radps);
  double v = sp.max_mps;
  // The door guard's jambs (with the safety layer), and the echo points C works with: each
  // reading on its transducer's axis, or, when a jamb explains it, among the jambs.
  const bool guarded = config_.safety.enabled && config_.use_sonar && r != nullptr;
  std::vector<Vec2> jambs = guarded ? DoorJambs(l, *r) : std::vector<Vec2>{};
  const bool door_known = !jambs.empty();
  echoes_.clear();
  join_echoes_.clear();
  if (r != nullptr) PlaceEchoes(*r, &jambs);
  floor_.clear();
  if (guarded && config_.use_camera && config_.safety.floor_memory_m > 0) {
    if (landmark && landmark->floor.scanned && landmark->odometry_pose &&
        now - landmark->stamp <= config_.max_landmark_age)
      RememberFloor(*landmark);
    if (!door_known && r->odometry_pose) PlaceFloor(*r->odometry_pose);
  }
  if (config_.use_sonar) {
    s.path_m = std::numeric_limits<double>::infinity();
    for (const Vec2& p : echoes_) s.path_m = std::min(s.path_m, AheadInPath(p, config_));
    if (r == nullptr) s.path_m = 0.0;
    if (!std::isinf(s.path_m)) {
      v = sp.max_mps * std::clamp((s.path_m - sp.stop_m) / (sp.slow_m - sp.stop_m), 0.0, 1.0);
      if (s.path_m > sp.stop_m) v = std::max(v, sp.min_mps);
    }
  } else {
    // Camera only: slow down as the landmark (the door's wall) comes near.
    s.path_m = std::numeric_limits<double>::infinity();
    if (l != nullptr && l->depth_m > 0) {
      v = std::max(sp.min_mps,
                   sp.max_mps * std::clamp((l->depth_m - 0.5) / (sp.slow_m + 0.5), 0.0, 1.0));
    }
  }
  v *= 1.0 - sp.turn_slowdown * std::abs(w) / sp.max_turn_radps;
  if (l != nullptr && l->depth_m >= 0 && l->depth_m < sp.door_slow_m) {
    v = std::min(v, sp.door_min_mps + (sp.max_mps - sp.door_min_mps) * l->depth_m / sp.door_slow_m);
  }
  s.command = {v, w};
  if (config_.safety.enabled && config_.use_sonar) {
    bool act = false;
    if (r == nullptr) {
      act = s.command.forward_mps != 0.0 || s.command.turn_radps != 0.0;
      s.command = {0.0, 0.0};
    } else {
      const double brake = v * v / (2 * config_.safety.decel_mps2);
      double guarded_path_m = s.path_m;
      for (const Vec2& p : join_echoes_)
        guarded_path_m = std::min(guarded_path_m, AheadInPath(p, config_));
      for (const Vec2& p : floor_)
        guarded_path_m = std::min(guarded_path_m, AheadInPath(p, config_));
      if (v > 0 && guarded_path_m < config_.safety.stop_path_m + brake) {
        act = true;
        s.command.forward_mps = 0.0;
      }
      // The body's corners sweep a circle when it turns.
      const double reach =
          std::hypot(config_.half_length_m, config_.half_width_m) + config_.safety.turn_margin_m;
      bool left_blocked = false, right_blocked = false;
      for (const Vec2& p : echoes_) {
        if (p.x <= 0.0 || p.Norm() > reach) continue;
        (p.y > 0 ? left_blocked : right_blocked) = true;
      }
      if ((w > 0 && left_blocked) || (w < 0 && right_blocked)) {
        act = true;
        s.command.turn_radps = 0.0;
      }
      for (const Vec2& j : jambs) {
        const bool in_path =
            j.x > 0 && std::abs(j.y) <= config_.half_width_m + config_.safety.turn_margin_m;
        if (in_path && v > 0 && j.x - config_.half_length_m < config_.safety.stop_path_m + brake) {
          act = true;
          s.command.forward_mps = 0.0;
        }
        if (s.command.turn_radps != 0.0 && SweepHits(j, w > 0 ? 1.0 : -1.0)) {
          act = true;
          s.command.turn_radps = 0.0;
        }
      }
      if (s.command.turn_radps != 0.0 && SweepBlocked(w > 0 ? 1.0 : -1.0)) {
        act = true;
        s.command.turn_radps = 0.0;
      }
      // The arc check, once the turn is settled (a refused turn leaves the straight path).
      if (s.command.forward_mps > 0 && s.command.turn_radps != 0.0 &&
          config_.safety.arc_reaction_s > 0) {
        const double v0 = s.command.forward_mps, w0 = s.command.turn_radps;
        const double react = config_.safety.arc_reaction_s, decel = config_.safety.decel_mps2;
        const double forward_m = v0 * react + v0 * v0 / (2 * decel);
        const double turn_rad = w0 * (react + v0 / decel);
        bool hit = false;
        auto check = [&](Vec2 q) { hit = hit || MotionHits(q, forward_m, turn_rad); };
        for (const Vec2& j : jambs) check(j);
        for (const Vec2& p : echoes_) check(p);
        for (const Vec2& p : join_echoes_) check(p);
        for (const Vec2& p : floor_) check(p);
        if (hit) {
          act = true;
          s.command.forward_mps = 0.0;
        }
      }
      // Escape: held with neither forward motion nor a turn for escape_after_s, turn in place
      // away from the nearest echo point, to a side whose sweep is clear.
      // (The speed rule's own stop counts: an echo within stop_m ahead and the turn refused.)
      const SafetyConfig& sc = config_.safety;
      const bool held =
          (v > 0 || w != 0.0) && s.command.forward_mps == 0.0 && s.command.turn_radps == 0.0;
      if (!held || sc.escape_after_s <= 0) {
        held_since_.reset();
      } else if (!held_since_) {
        held_since_ = now;
      }
      const bool escape = held_since_ && now - *held_since_ >= FromSeconds(sc.escape_after_s);
      if (!held) escape_sign_ = 0.0;
      if (escape) {
        auto clear = [&](double sign) {
          if (sign > 0 ? left_blocked : right_blocked) return false;
          for (const Vec2& j : jambs)
            if (SweepHits(j, sign)) return false;
          return !SweepBlocked(sign);
        };
        if (escape_sign_ == 0.0 || !clear(escape_sign_)) {
          const double away = NearestEchoY(jambs) > 0 ? -1.0 : 1.0;
          escape_sign_ = clear(away) ? away : clear(-away) ? -away : 0.0;
        }
        s.command.turn_radps = escape_sign_ * sc.escape_turn_radps;
      }
    }
    if (r != nullptr) warmed_up_ = true;
    // Before the first fresh ranges (the sonar warming up) the robot is held still but
    // nothing is counted: only stops after the sensors came up are interventions.
    if (!warmed_up_) act = false;
    s.safety_acted = act;
    if (act) {
      ++safety_ticks_;
      if (!acting_) ++interventions_;
    }
    acting_ = act;
  }
  return s;
}

void FusionProcessor::RememberFloor(const LandmarkFix& l) {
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

void FusionProcessor::PlaceFloor(const Pose2& pose) {
  const double reach = config_.safety.floor_range_m;
  for (const FloorPoint& m : floor_memory_) {
    const Vec2 q = pose.InverseTransform(m.at_odo);
    if (q.Norm() <= reach) floor_.push_back(q);
  }
}

std::vector<Vec2> FusionProcessor::Jambs(const LandmarkFix* l) const {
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

std::vector<Vec2> FusionProcessor::DoorJambs(const LandmarkFix* l, const RangeFix& r) {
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

void FusionProcessor::PlaceEchoes(const RangeFix& r, std::vector<Vec2>* jambs) {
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
    const std::size_t guard_jambs = jambs->size();
    std::optional<Vec2> at_jamb;
    double best = tol;
    for (std::size_t k = 0; k < guard_jambs && cone > 0; ++k) {
      const Vec2 d = (*jambs)[k] - t.position_m;
      const double bearing = std::atan2(d.y, d.x);
      const double err = std::abs(d.Norm() - r.range_m[u]);
      if (std::abs(WrapAngle(bearing - t.heading_rad)) <= cone && err <= best) {
        best = err;
        at_jamb = t.position_m + UnitFromAngle(bearing) * r.range_m[u];
      }
    }
    if (at_jamb) {
      jambs->push_back(*at_jamb);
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

double FusionProcessor::NearestEchoY(const std::vector<Vec2>& extra) const {
  double best = std::numeric_limits<double>::infinity(), y = 0.0;
  auto take = [&](Vec2 p) {
    if (p.Norm() < best) {
      best = p.Norm();
      y = p.y;
    }
  };
  for (const Vec2& p : echoes_) take(p);
  for (const Vec2& p : extra) take(p);
  for (const Vec2& p : floor_) take(p);
  return y;
}

bool FusionProcessor::MotionHits(Vec2 q, double forward_m, double turn_rad) const {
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

bool FusionProcessor::SweepHits(Vec2 q, double sign) const {
  return MotionHits(q, 0.0, sign * config_.safety.sweep_rad);
}

bool FusionProcessor::SweepBlocked(double sign) const {
  auto hits = [&](Vec2 q) { return SweepHits(q, sign); };
  bool blocked = false;
  for (const Vec2& p : echoes_) blocked = blocked || hits(p);
  for (const Vec2& p : join_echoes_) blocked = blocked || hits(p);
  for (const Vec2& p : floor_) blocked = blocked || hits(p);
  return blocked;
}

}  // namespace sv
