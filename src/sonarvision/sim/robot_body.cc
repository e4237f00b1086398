#include "sonarvision/sim/robot_body.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sonarvision/core/error.h"

namespace sv {
namespace {

constexpr double kMaxSize_m = 5.0;
constexpr double kOutsideSlack_m = 0.1;

std::string Mm(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f mm", m * 1000.0);
  return b;
}

}  // namespace

double RobotBody::ReachFromCenter_m() const {
  return std::hypot(std::abs(center_offset_m) + length_m / 2, width_m / 2);
}

void RobotBody::Validate() const {
  if (!(length_m > 0.0 && length_m <= kMaxSize_m && width_m > 0.0 && width_m <= kMaxSize_m))
    throw InputError("sim: robot body: length and width must be in (0, 5] m");
  if (!(std::abs(center_offset_m) < length_m / 2))
    throw InputError("sim: robot body: the centre of rotation must lie inside the body");
  if (transducers.empty()) throw InputError("sim: robot body: needs at least one sonar");
  for (const TransducerPose& t : transducers) {
    if (!std::isfinite(t.position_m.x) || !std::isfinite(t.position_m.y) ||
        !std::isfinite(t.heading_rad))
      throw InputError("sim: robot body: transducer poses must be finite");
  }
}

RobotBody RobotBodyFromParams(const RobotParams& p, const std::string& file) {
  if (!(p.length_mm > 0.0 && p.width_mm > 0.0))
    throw InputError(file + ": RobotLength and RobotWidth: must be given and > 0");
  if (p.length_mm > kMaxSize_m * 1000.0 || p.width_mm > kMaxSize_m * 1000.0)
    throw InputError(file +
                     ": RobotLength and RobotWidth: the simulator models bodies of at "
                     "most 5000 mm");
  const double front = p.length_front_mm > 0.0 ? p.length_front_mm : p.length_mm / 2;
  const double rear = p.length_rear_mm > 0.0 ? p.length_rear_mm : p.length_mm / 2;
  if (std::abs(front + rear - p.length_mm) > 1.0) {
    char b[200];
    std::snprintf(b, sizeof b,
                  ": RobotLengthFront + RobotLengthRear: %.0f + %.0f mm, not RobotLength "
                  "(%.0f mm)",
                  front, rear, p.length_mm);
    throw InputError(file + b);
  }
  if (p.sonar.empty())
    throw InputError(file + ": SonarNum: the simulated robot needs at least one SonarUnit");
  RobotBody b;
  b.length_m = (front + rear) / 1000.0;
  b.width_m = p.width_mm / 1000.0;
  b.center_offset_m = (front - rear) / 2000.0;
  b.transducers = p.Transducers();
  const double x_lo = -rear / 1000.0 - kOutsideSlack_m, x_hi = front / 1000.0 + kOutsideSlack_m;
  const double y_hi = b.width_m / 2 + kOutsideSlack_m;
  for (std::size_t k = 0; k < b.transducers.size(); ++k) {
    const Vec2 at = b.transducers[k].position_m;
    if (at.x < x_lo || at.x > x_hi || std::abs(at.y) > y_hi)
      throw InputError(file + ": SonarUnit " + std::to_string(p.sonar[k].index) + ": at (" +
                       Mm(at.x) + ", " + Mm(at.y) + "), more than 100 mm outside the body");
  }
  b.Validate();
  return b;
}

RobotBody LoadRobotBody(const std::filesystem::path& file) {
  return RobotBodyFromParams(LoadRobotParams(file), file.string());
}

}  // namespace sv
