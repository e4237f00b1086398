#pragma once
// A run as an MCAP log (docs/logging.md): the world once (a foxglove.SceneUpdate for the 3D
// panel, and its YAML as an attachment so `log replay` can redraw it), then as the run goes the
// robot's pose, odometry, every sonar reading (raw) and B's filtered ranges, camera frames
// (JPEG, foxglove.CompressedImage), A's landmark fixes, C's inputs and output, the drive
// commands, the safety layer's interventions and events (foxglove.Log). Channels are JSON with
// JSON schemas: Foxglove's where one fits, ours (sv.*) elsewhere. Thread-safe.
//
// @code
//   RunLog log("run.mcap", world, world_yaml, {});
//   log.Pose(t, truth.pose);
//   log.Range(t, reading);
//   log.Close();   // the file appears (atomically) only now
// @endcode

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/log/mcap.h"
#include "sonarvision/robot/robot.h"
#include "sonarvision/sim/world.h"

namespace sv {

struct RunLogOptions {
  McapCompression compression = McapCompression::kZstd;
  bool images = true;  ///< camera frames are written when given
  int jpeg_quality = 85;
  std::string pose_frame = "world";  ///< "world" (the simulator's truth) or "odom"
};

/// The topics, for tests and `log info`.
namespace run_topics {
inline constexpr const char* kWorld = "/world";
inline constexpr const char* kPose = "/robot/pose";
inline constexpr const char* kOdometry = "/robot/odometry";
inline constexpr const char* kSonarRaw = "/sonar/raw";
inline constexpr const char* kSonarFiltered = "/sonar/filtered";
inline constexpr const char* kImage = "/camera/image";
inline constexpr const char* kLandmark = "/landmark";
inline constexpr const char* kFusion = "/fusion";
inline constexpr const char* kCmdVel = "/cmd_vel";
inline constexpr const char* kSafety = "/safety";
inline constexpr const char* kEvents = "/events";
}  // namespace run_topics

class RunLog {
 public:
  /// `world_yaml` may be empty (no attachment: `log replay` then draws the path alone).
  RunLog(const std::filesystem::path& path, const World& world, const std::string& world_yaml,
         RunLogOptions options);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  void Pose(double t_s, const Pose2& pose);
  void Odometry(double t_s, const OdometryReading& o);
  void Range(double t_s, const RangeReading& r);
  void Filtered(double t_s, const RangeFix& fix);
  void Image(double t_s, const ImageBgr& image);
  void Landmark(double t_s, const LandmarkFix& fix);
  void Fusion(double t_s, const FusionStep& step);
  void Command(double t_s, const DriveCommand& cmd);
  /// level: "debug", "info", "warning", "error".
  void Event(double t_s, const std::string& level, const std::string& name,
             const std::string& message);
  /// Finishes and renames the file into place.
  void Close();
  const McapWriterStats& stats() const;

 private:
  struct Channels;
  mutable std::mutex mu_;  // every method may be called from any thread
  std::unique_ptr<McapWriter> w_;
  std::unique_ptr<Channels> ch_;
  RunLogOptions options_;
};

/// What `log replay` needs from a run log: the world (from the attachment, if any), the poses
/// and the sonar readings of the pose channel's robot.
struct RunLogReplay {
  std::string world_yaml;
  struct Sample {
    double t_s = 0.0;
    Pose2 pose;
  };
  std::vector<Sample> poses;
  std::vector<std::pair<double, RangeReading>> ranges;
  std::uint64_t safety_events = 0;
};
/// Throws McapError (a bad file) or InputError (a message that is not what its channel says).
RunLogReplay ReadRunLog(const std::filesystem::path& path);

/// Base64 (RFC 4648, with padding), as JSON channels carry bytes.
std::string Base64(std::string_view bytes);

}  // namespace sv
