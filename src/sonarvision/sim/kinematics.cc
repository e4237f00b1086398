#include "sonarvision/sim/kinematics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sonarvision/core/error.h"

namespace sv {

void DriveLimits::Validate() const {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InputError(std::string("drive limits: ") + name + ": must be > 0");
    }
  };
  pos(max_forward_mps, "max_forward_mps");
  pos(max_turn_radps, "max_turn_radps");
  pos(accel_mps2, "accel_mps2");
  pos(decel_mps2, "decel_mps2");
  pos(turn_accel_radps2, "turn_accel_radps2");
}

namespace {
double Approach(double current, double target, double accel, double decel, double dt) {
  // Speeding up (same sign, larger magnitude) uses accel; anything else slows first.
  const bool speeding_up = current * target >= 0.0 && std::abs(target) > std::abs(current);
  const double rate = speeding_up ? accel : decel;
  const double max_delta = rate * dt;
  return current + std::clamp(target - current, -max_delta, max_delta);
}
}  // namespace

DriveState StepDrive(const DriveState& s, const DriveCommand& cmd, const DriveLimits& l,
                     double dt) {
  const double v_cmd = std::isfinite(cmd.forward_mps) ? cmd.forward_mps : 0.0;
  const double w_cmd = std::isfinite(cmd.turn_radps) ? cmd.turn_radps : 0.0;
  const double v_target = std::clamp(v_cmd, -l.max_forward_mps, l.max_forward_mps);
  const double w_target = std::clamp(w_cmd, -l.max_turn_radps, l.max_turn_radps);
  return {Approach(s.forward_mps, v_target, l.accel_mps2, l.decel_mps2, dt),
          Approach(s.turn_radps, w_target, l.turn_accel_radps2, l.turn_accel_radps2, dt)};
}

Pose2 IntegrateUnicycle(const Pose2& p, double c0, double s0, double v, double w, double dt,
                        double* c1, double* s1) {
  const double dth = w * dt;
  const double h1 = p.heading_rad + dth;
  *c1 = std::cos(h1);
  *s1 = std::sin(h1);
  double dx, dy;
  if (std::abs(dth) < 1e-9) {
    // Chord of a (nearly) straight arc: direction at mid-heading.
    const double cm = c0 + *c1, sm = s0 + *s1;
    const double norm = std::sqrt(cm * cm + sm * sm);
    dx = v * dt * cm / norm;
    dy = v * dt * sm / norm;
  } else {
    const double r = v / w;
    dx = r * (*s1 - s0);
    dy = -r * (*c1 - c0);
  }
  return {p.x_m + dx, p.y_m + dy, WrapAngle(h1)};
}

Pose2 IntegrateUnicycle(const Pose2& p, double v, double w, double dt) {
  const double dth = w * dt;
  double dx, dy;
  if (std::abs(dth) < 1e-9) {
    const double mid = p.heading_rad + dth / 2;
    dx = v * dt * std::cos(mid);
    dy = v * dt * std::sin(mid);
  } else {
    const double r = v / w;
    dx = r * (std::sin(p.heading_rad + dth) - std::sin(p.heading_rad));
    dy = -r * (std::cos(p.heading_rad + dth) - std::cos(p.heading_rad));
  }
  return {p.x_m + dx, p.y_m + dy, WrapAngle(p.heading_rad + dth)};
}

}  // namespace sv
