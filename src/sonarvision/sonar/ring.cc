#include "sonarvision/sonar/ring.h"

#include <cmath>

#include "sonarvision/core/error.h"

namespace sv {

std::vector<TransducerPose> Pioneer3AtFrontRing() {
  // x, y (mm), heading (deg): ARIA params/p3at.p, front ring.
  struct Row {
    double x, y, th;
  };
  static constexpr Row kRows[8] = {{147, 136, 90},   {193, 119, 50},  {227, 79, 30},
                                   {245, 27, 10},    {245, -27, -10}, {227, -79, -30},
                                   {193, -119, -50}, {147, -136, -90}};
  std::vector<TransducerPose> out;
  for (const Row& r : kRows) {
    out.push_back({{r.x / 1000.0, r.y / 1000.0}, Angle::Degrees(r.th).radians()});
  }
  return out;
}

void CheckControllerFrontRing(const std::vector<TransducerPose>& ring, const std::string& what) {
  const std::string head = what +
                           ": the controllers need 8 front sonars (units 0-7, left to "
                           "right, within +-90 deg): ";
  const int n = static_cast<int>(ring.size());
  if (n < kControllerFrontSonars) throw InputError(head + "the robot has " + std::to_string(n));
  constexpr double kSide_rad = kPi / 2 + 1e-9;
  for (int k = 0; k < kControllerFrontSonars; ++k) {
    const double th = ring[static_cast<std::size_t>(k)].heading_rad;
    if (!(std::abs(th) <= kSide_rad))
      throw InputError(head + "unit " + std::to_string(k) + " faces " +
                       std::to_string(static_cast<int>(std::lround(th * 180.0 / kPi))) + " deg");
    if (k > 0 && !(th < ring[static_cast<std::size_t>(k) - 1].heading_rad))
      throw InputError(head + "unit " + std::to_string(k) + " is not right of unit " +
                       std::to_string(k - 1));
  }
}

}  // namespace sv
