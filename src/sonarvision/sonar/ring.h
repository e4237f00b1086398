#pragma once
// Sonar ring geometry. The Pioneer 3-AT front ring: 8 transducers at +-10, +-30, +-50 and
// +-90 degrees, positions from ARIA's p3at parameters (see docs/arcos.md).

#include <vector>

#include "sonarvision/robot/robot.h"

namespace sv {

/// The 8 front transducers of a Pioneer 3-AT, index 0 = left (+90 deg) to 7 = right (-90 deg),
/// as ARCOS numbers them.
std::vector<TransducerPose> Pioneer3AtFrontRing();

/// Pioneer 3-AT body dimensions (m).
inline constexpr double kP3atLength_m = 0.626;
inline constexpr double kP3atWidth_m = 0.505;

}  // namespace sv
