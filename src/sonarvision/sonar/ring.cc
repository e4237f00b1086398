#include "sonarvision/sonar/ring.h"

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

}  // namespace sv
