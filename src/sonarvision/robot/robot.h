#pragma once
// The small interfaces every robot implements, simulated or real. Controllers and scenarios see
// only these and a Clock; apps and end-to-end tests choose the implementation.

#include <cstdint>
#include <optional>
#include <vector>

#include "sonarvision/core/geometry.h"
#include "sonarvision/core/image.h"
#include "sonarvision/core/time.h"

namespace sv {

/// One range reading from one transducer. `echo` is false when no echo came back, in which
/// case range_m is the sensor's maximum range (as a Pioneer reports it).
struct RangeReading {
  int transducer = 0;
  double range_m = 0.0;
  bool echo = true;
  TimePoint stamp{};
};

/// Odometry: the pose the robot believes (integrated wheel motion), its velocities, and
/// whether the wheels are stalled (pushing against something).
struct OdometryReading {
  Pose2 pose;
  double forward_mps = 0.0;
  double turn_radps = 0.0;
  bool stalled = false;
  TimePoint stamp{};
};

/// A velocity command: forward speed (m/s) and turn rate (rad/s, counter-clockwise positive).
struct DriveCommand {
  double forward_mps = 0.0;
  double turn_radps = 0.0;
  bool operator==(const DriveCommand&) const = default;
};

/// Where a transducer sits on the robot: position (m) and pointing direction in the robot frame.
struct TransducerPose {
  Vec2 position_m;
  double heading_rad = 0.0;
};

/// Range readings that arrived since the last call, oldest first.
class RangeSource {
 public:
  virtual ~RangeSource() = default;
  virtual std::vector<RangeReading> TakeRanges() = 0;
  virtual const std::vector<TransducerPose>& Transducers() const = 0;
  virtual double MaxRange_m() const = 0;
};

class OdometrySource {
 public:
  virtual ~OdometrySource() = default;
  virtual OdometryReading Odometry() const = 0;
};

class DriveSink {
 public:
  virtual ~DriveSink() = default;
  virtual void Drive(const DriveCommand& cmd) = 0;
};

/// One camera frame with the odometry read when it was captured.
struct CameraFrame {
  ImageBgr image;
  OdometryReading odometry;
  TimePoint stamp{};
  std::uint64_t sequence = 0;  ///< 1 for the first frame of a source, then +1
};

/// Frames from a camera. TakeFrame() returns the newest frame not taken yet, or nullopt.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::optional<CameraFrame> TakeFrame() = 0;
};

/// A robot is the three together.
class RobotInterface : public RangeSource, public OdometrySource, public DriveSink {};

/// What a reactive controller sees at one tick: the latest reading of each transducer
/// (std::nullopt until the first one arrives) and the odometry.
struct SensorSnapshot {
  std::vector<std::optional<RangeReading>> latest_ranges;
  OdometryReading odometry;
  TimePoint now{};
};

/// Keeps the latest reading per transducer from a stream of RangeReadings.
class LatestRanges {
 public:
  explicit LatestRanges(int transducers) : latest_(static_cast<std::size_t>(transducers)) {}
  /// Ignores readings whose transducer index is out of range (hostile input) and counts them.
  void Add(const RangeReading& r);
  const std::vector<std::optional<RangeReading>>& latest() const { return latest_; }
  int rejected() const { return rejected_; }

 private:
  std::vector<std::optional<RangeReading>> latest_;
  int rejected_ = 0;
};

/// A controller turns a snapshot into a command. Deterministic given its inputs and state.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual DriveCommand Step(const SensorSnapshot& snapshot) = 0;
};

}  // namespace sv
