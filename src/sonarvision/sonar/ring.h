#pragma once
// Sonar ring geometry. The Pioneer 3-AT front ring: 8 transducers at +-10, +-30, +-50 and
// +-90 degrees, positions from ARIA's p3at parameters (see docs/arcos.md).

#include <string>
#include <vector>

#include "sonarvision/robot/robot.h"

namespace sv {

/// The 8 front transducers of a Pioneer 3-AT, index 0 = left (+90 deg) to 7 = right (-90 deg),
/// as ARCOS numbers them.
std::vector<TransducerPose> Pioneer3AtFrontRing();

/// The front sonars the controllers read: units 0 to 7 of a ring, left (+90 deg) to right
/// (-90 deg), as on every Pioneer. Units past the eighth (a rear ring, an upper deck) are not
/// read by them.
inline constexpr int kControllerFrontSonars = 8;

/// Checks that a ring can feed the controllers: at least 8 units, units 0 to 7 facing forward
/// (headings within +-90 deg) in order from left to right (headings falling).
/// @throws InputError "WHAT: the controllers need 8 front sonars ...: <what is wrong>".
void CheckControllerFrontRing(const std::vector<TransducerPose>& ring, const std::string& what);

/// Pioneer 3-AT body dimensions (m).
inline constexpr double kP3atLength_m = 0.626;
inline constexpr double kP3atWidth_m = 0.505;

}  // namespace sv
