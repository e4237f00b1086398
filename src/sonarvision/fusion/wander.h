#pragma once
// A simple reactive controller: wander with sonar-based obstacle avoidance. It exercises the
// simulator; the fusion controller of the paper comes with the navigation issue.
//
// Rules (ranges are the latest reading per transducer, a missing one counts as max range):
//  - front = min of the +-10 and +-30 deg transducers; sides = min of +-50 / +-90 deg;
//  - front < stop_m (or a +-50 deg reading < 0.7 stop_m): turn in place toward the more open side
//  (larger sum of the three ranges
//    on that side), keeping that direction until the
//    front clears (hysteresis, so it never dithers);
//  - otherwise drive at cruise speed scaled by front clearance, steer away from the nearer side,
//    plus a slowly changing random bias (seeded) so it explores.

#include "sonarvision/core/rng.h"
#include "sonarvision/robot/robot.h"

namespace sv {

struct WanderConfig {
  double cruise_mps = 0.4;
  double stop_m = 0.5;         ///< front range that triggers turning in place
  double slow_m = 1.2;         ///< front range below which it slows
  double turn_radps = 0.6;     ///< turn rate when turning in place
  double side_gain = 0.8;      ///< rad/s per metre of side imbalance (within 1.5 m)
  double wander_radps = 0.15;  ///< magnitude of the random bias
  double wander_period_s = 4.0;
  void Validate() const;
};

class WanderController final : public Controller {
 public:
  WanderController(WanderConfig config, Rng rng);
  DriveCommand Step(const SensorSnapshot& snapshot) override;

 private:
  WanderConfig config_;
  Rng rng_;
  int turning_ = 0;  // 0 = not turning in place, +1 left, -1 right
  double bias_radps_ = 0.0;
  double next_bias_s_ = 0.0;
};

}  // namespace sv
