#pragma once
// Fixes and a policy for the fusion module's tests: a constant-turn policy, an open sonar ring, a
// landmark's door seen ahead, and virtual time points.

#include <string>

#include "sonarvision/fusion/fusion_processor.h"

namespace sv::test {

inline TimePoint At(double s) { return TimePoint(FromSeconds(s)); }

/// Turns at a fixed rate and records what it was given.
class ConstantPolicy final : public SteeringPolicy {
 public:
  explicit ConstantPolicy(double w) : w_(w) {}
  double TurnRadps(const FusionInputs&, const RangeFix* r, const LandmarkFix* l) override {
    saw_ranges = r != nullptr;
    saw_landmark = l != nullptr;
    return w_;
  }
  std::string name() const override { return "constant"; }
  double w_;
  bool saw_ranges = false, saw_landmark = false;
};

/// A fix of a landmark seen at t = 0 whose door's wall is depth_m ahead of the camera, square
/// to the robot, its centre centre_left_m to the left (the circles 0.6 m either side, 0.3 m up).
inline LandmarkFix DoorAhead(double depth_m, double centre_left_m) {
  LandmarkFix l;
  l.source = LandmarkSource::kDetected;
  l.left_uv = {-(centre_left_m + 0.6) / depth_m, -0.3 / depth_m};
  l.right_uv = {-(centre_left_m - 0.6) / depth_m, -0.3 / depth_m};
  l.depth_m = depth_m;
  l.stamp = At(0.0);
  return l;
}

/// Every transducer reads 5 m (nothing near), stamped at t.
inline RangeFix Open(double t) {
  RangeFix r;
  r.range_m.fill(5.0);
  r.valid.fill(true);
  r.stamp = At(t);
  return r;
}

}  // namespace sv::test
