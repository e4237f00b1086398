#include "sonarvision/fusion/fusion_processor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sonarvision/core/error.h"
#include "sonarvision/fusion/safety_layer.h"
#include "sonarvision/sonar/ring.h"

namespace sv {

void SpeedRule::Validate() const {
  if (!(max_mps > 0 && max_mps <= 2.0)) throw InputError("speed.max_mps: must be in (0, 2]");
  if (!(min_mps >= 0 && min_mps <= max_mps)) throw InputError("speed.min_mps: 0..max_mps");
  if (!(stop_m >= 0 && slow_m > stop_m))
    throw InputError("speed.stop_m, speed.slow_m: need 0 <= stop_m < slow_m");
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
  if (max_range_age <= Duration::zero()) throw InputError("fusion.max_range_age_s: must be > 0");
  if (max_landmark_age <= Duration::zero())
    throw InputError("fusion.max_landmark_age_s: must be > 0");
  if (!ring.empty() && ring.size() != kRingTransducers)
    throw InputError("fusion.ring: needs exactly 8 transducers");
  if (!(half_length_m > 0 && half_width_m > 0))
    throw InputError("fusion.half_length_m, fusion.half_width_m: must be > 0");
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

double PathClearance(const RangeFix& ranges, const FusionConfig& c) {
  double best = std::numeric_limits<double>::infinity();
  ForEchoPoints(ranges, c, [&](Vec2 p) { best = std::min(best, AheadInPath(p, c)); });
  return best;
}

FusionProcessor::FusionProcessor(FusionConfig config, SteeringPolicy* policy)
    : config_(std::move(config)), policy_(policy), safety_(config_) {
  config_.Validate();
  if (policy_ == nullptr) throw InputError("fusion: no steering policy");
}

void FusionProcessor::Reset() {
  history_.Clear();
  safety_.Reset();
  ticks_ = 0;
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
  double w = policy_->TurnRadps(s.inputs, r, l);
  if (!std::isfinite(w)) w = 0.0;
  s.policy_turn_radps = w;
  if (labeler != nullptr) s.label_radps = labeler->TurnRadps(s.inputs, r, l);
  if (std::isfinite(turn_perturbation_radps)) w += turn_perturbation_radps;
  w = std::clamp(w, -config_.speed.max_turn_radps, config_.speed.max_turn_radps);
  safety_.Place(r, l, landmark, now);
  const double v = Speed(r, l, w, &s.path_m);
  s.command = {v, w};
  if (config_.safety.enabled && config_.use_sonar)
    s.safety_acted = safety_.Guard(r, v, w, now, &s.command);
  return s;
}

double FusionProcessor::Speed(const RangeFix* r, const LandmarkFix* l, double w,
                              double* path_m) const {
  const SpeedRule& sp = config_.speed;
  double v = sp.max_mps;
  *path_m = std::numeric_limits<double>::infinity();
  if (config_.use_sonar) {
    for (const Vec2& p : safety_.echoes()) *path_m = std::min(*path_m, AheadInPath(p, config_));
    if (r == nullptr) *path_m = 0.0;
    if (!std::isinf(*path_m)) {
      v = sp.max_mps * std::clamp((*path_m - sp.stop_m) / (sp.slow_m - sp.stop_m), 0.0, 1.0);
      if (*path_m > sp.stop_m) v = std::max(v, sp.min_mps);
    }
  } else if (l != nullptr && l->depth_m > 0) {
    // Camera only: slow down as the landmark (the door's wall) comes near.
    v = std::max(sp.min_mps,
                 sp.max_mps * std::clamp((l->depth_m - 0.5) / (sp.slow_m + 0.5), 0.0, 1.0));
  }
  v *= 1.0 - sp.turn_slowdown * std::abs(w) / sp.max_turn_radps;
  if (l != nullptr && l->depth_m >= 0 && l->depth_m < sp.door_slow_m) {
    v = std::min(v, sp.door_min_mps + (sp.max_mps - sp.door_min_mps) * l->depth_m / sp.door_slow_m);
  }
  return v;
}

}  // namespace sv
