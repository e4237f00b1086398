#include "sonarvision/fusion/wander.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sonarvision/core/error.h"

namespace sv {

void WanderConfig::Validate() const {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0)) throw InputError(std::string("wander: ") + name + ": must be > 0");
  };
  pos(cruise_mps, "cruise_mps");
  pos(stop_m, "stop_m");
  pos(turn_radps, "turn_radps");
  pos(wander_period_s, "wander_period_s");
  if (!(slow_m > stop_m)) throw InputError("wander: slow_m: must be > stop_m");
}

WanderController::WanderController(WanderConfig config, Rng rng) : config_(config), rng_(rng) {
  config_.Validate();
}

DriveCommand WanderController::Step(const SensorSnapshot& snap) {
  const auto& r = snap.latest_ranges;
  auto range = [&](std::size_t i) { return i < r.size() && r[i] ? r[i]->range_m : 5.0; };
  // Pioneer front ring order: 0 = +90 (left) ... 7 = -90 (right).
  const double front = std::min({range(2), range(3), range(4), range(5)});
  const double left = std::min(range(0), range(1));
  const double right = std::min(range(6), range(7));
  const double t = ToSeconds(snap.now);
  if (t >= next_bias_s_) {
    bias_radps_ = rng_.Uniform(-config_.wander_radps, config_.wander_radps);
    next_bias_s_ = t + config_.wander_period_s;
  }
  if (turning_ != 0) {
    if (front > config_.stop_m * 1.6) {
      turning_ = 0;
    } else {
      return {0.0, turning_ * config_.turn_radps};
    }
  }
  // A corner close on a diagonal (+-50 deg) is as much in the way as one ahead.
  const double diagonal = std::min(range(1), range(6));
  if (front < config_.stop_m || diagonal < config_.stop_m * 0.7) {
    const double l = range(0) + range(1) + range(2), rr = range(5) + range(6) + range(7);
    turning_ = l >= rr ? 1 : -1;
    return {0.0, turning_ * config_.turn_radps};
  }
  const double scale =
      std::clamp((front - config_.stop_m) / (config_.slow_m - config_.stop_m), 0.25, 1.0);
  const double imbalance = std::min(left, 1.5) - std::min(right, 1.5);
  const double w = config_.side_gain * imbalance + bias_radps_;
  return {config_.cruise_mps * scale, std::clamp(w, -config_.turn_radps, config_.turn_radps)};
}

}  // namespace sv
