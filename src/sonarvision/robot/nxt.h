#pragma once
// The recognition paper's robot: a Lego Mindstorms NXT with two driven wheels, its ultrasonic
// sensor on a pan/tilt mount turned by two servo motors, and a webcam. The NXT is driven by
// request and reply (set motors, read a sensor), so this interface is synchronous: scenarios
// issue commands and let time pass with Wait(), which steps the simulator in virtual time or
// sleeps on a real robot.
//
// @code
//   robot.Drive({0.1, 0.0});
//   robot.Wait(std::chrono::milliseconds(100));
//   const UltrasonicReading r = robot.Ping();
//   if (r.echo && r.range_cm <= 20) robot.Drive({});
// @endcode

#include "sonarvision/core/geometry.h"
#include "sonarvision/core/time.h"
#include "sonarvision/robot/robot.h"

namespace sv {

/// One reading of the NXT ultrasonic sensor: whole centimetres, 0..255; 255 means no echo.
struct UltrasonicReading {
  int range_cm = 255;
  bool echo = false;
  TimePoint stamp{};
};

/// The sensor mount's angles. Pan is positive to the left, tilt positive up; (0, 0) points
/// along the robot's heading, level.
struct MountAngles {
  Angle pan, tilt;
};

class NxtInterface {
 public:
  virtual ~NxtInterface() = default;
  /// Wheel motion as a unicycle command (the two motors' speeds follow from it).
  virtual void Drive(const DriveCommand& cmd) = 0;
  virtual OdometryReading Odometry() const = 0;
  /// Turns the mount by these amounts. Servo motors: the angle reached differs a little from
  /// the one commanded, and the error accumulates from move to move.
  virtual void MoveMount(Angle d_pan, Angle d_tilt) = 0;
  /// The sum of the commands since the start (what the robot believes).
  virtual MountAngles Mount() const = 0;
  /// Fires the ultrasonic sensor once (the NXT sensor needs about 20-30 ms per reading).
  virtual UltrasonicReading Ping() = 0;
  /// The newest webcam frame.
  virtual CameraFrame Grab() = 0;
  /// Lets `d` pass with the last drive command in effect.
  virtual void Wait(Duration d) = 0;
  virtual TimePoint Now() const = 0;
};

}  // namespace sv
