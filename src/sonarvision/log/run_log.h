#pragma once
// A run as an MCAP log (docs/logging.md): the world once (a foxglove.SceneUpdate for the 3D
// panel, and its YAML as an attachment so `log replay` can redraw it), then as the run goes the
// robot's pose, odometry, every sonar reading (raw) and B's filtered ranges, camera frames
// (JPEG, foxglove.CompressedImage), A's landmark fixes, C's inputs and output, the drive
// commands, the safety layer's interventions and events (foxglove.Log). The channels are those
// of the options' profile (run_channels.h): JSON with JSON schemas by default. Thread-safe, and
// cheap for
// the caller: each call queues its data and a writer thread formats, compresses and writes it
// (in call order; a writer far behind makes the callers wait, nothing is dropped).
//
// @code
//   RunLog log("run.mcap", scene, world_yaml, {});
//   log.Pose(t, truth.pose);
//   log.Range(t, reading);
//   log.Close();   // the summary and index; a killed run leaves the completed chunks
// @endcode

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/log/mcap.h"
#include "sonarvision/log/run_channels.h"
#include "sonarvision/log/run_log_scene.h"
#include "sonarvision/robot/robot.h"

namespace sv {

struct RunLogOptions {
  McapCompression compression = McapCompression::kZstd;
  bool images = true;  ///< camera frames are written when given
  int jpeg_quality = 85;
  int zstd_level = 1;                   ///< zstd's fastest level: logging must not slow the run
  std::size_t chunk_bytes = 256 << 10;  ///< uncompressed bytes per chunk (the last one is
                                        ///< compressed at Close(): small keeps that short)
  std::string pose_frame = "world";     ///< "world" (the simulator's truth) or "odom"
  LogProfile profile = LogProfile::kJson;
  /// Wall seconds a chunk stays open at most: a killed run loses at most about this much.
  double chunk_max_s = 1.0;
  /// A second destination of every message (a live view's server), given each one on the
  /// writer thread with its channel's index in RunChannelTable(profile, ...). Must outlive the
  /// RunLog; its Put must not block.
  MessageSink* also = nullptr;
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

/// A run's MCAP log, written on a thread of its own.
class RunLog {
 public:
  /// `world_yaml` may be empty (no attachment: `log replay` then draws the path alone). An
  /// empty `path` writes no file: the messages go to `options.also` alone.
  RunLog(const std::filesystem::path& path, const RunLogScene& scene, const std::string& world_yaml,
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
  /// Command, Pose and Odometry of one control step at once (one queue entry for the three).
  void Step(double t_s, const DriveCommand& cmd, const Pose2& pose, const OdometryReading& o);
  /// level: "debug", "info", "warning", "error".
  void Event(double t_s, const std::string& level, const std::string& name,
             const std::string& message);
  /// Writes what is queued and finishes the file (summary, index, footer). The file is written
  /// in place, chunk by chunk as they complete: without Close() (a crash, a kill) it holds the
  /// completed chunks, which `log info` reads and `log recover` indexes. Throws McapError if
  /// a write failed.
  void Close();
  /// After Close(). All zero without a file.
  const McapWriterStats& stats() const;

 private:
  class Sink;
  static constexpr std::size_t kMaxPending = 1 << 16, kWakeAt = 512;
  // What a call queues: the frequent messages by value (no allocation on the caller's thread,
  // whose heap the writer would otherwise free into), the rest as a job.
  struct PoseItem {
    double t;
    Pose2 pose;
  };
  struct OdometryItem {
    double t;
    OdometryReading odometry;
  };
  struct RangeItem {
    double t;
    RangeReading reading;
  };
  struct FilteredItem {
    double t;
    RangeFix fix;
  };
  struct CommandItem {
    double t;
    DriveCommand command;
  };
  struct FusionItem {
    double t;
    FusionStep step;
  };
  struct StepItem {
    double t;
    DriveCommand command;
    Pose2 pose;
    OdometryReading odometry;
  };
  using Item = std::variant<PoseItem, OdometryItem, RangeItem, FilteredItem, CommandItem, StepItem,
                            FusionItem, std::function<void()>>;
  void Post(Item item);
  void Work();
  void DoPose(double t_s, const Pose2& pose);
  void DoOdometry(double t_s, const OdometryReading& o);
  void DoRange(double t_s, const RangeReading& r);
  void DoFiltered(double t_s, const RangeFix& fix);
  void DoImage(double t_s, const ImageBgr& image);
  void DoLandmark(double t_s, const LandmarkFix& fix);
  void DoFusion(double t_s, const FusionStep& step);
  void DoCommand(double t_s, const DriveCommand& cmd);
  void DoEvent(double t_s, const std::string& level, const std::string& name,
               const std::string& message);

  std::unique_ptr<McapWriter> w_;  // the worker's (the constructor's before it starts)
  std::unique_ptr<RunEncoder> enc_;
  std::unique_ptr<Sink> sink_;
  RunLogOptions options_;
  std::mutex mu_;
  std::condition_variable ready_, space_;
  std::vector<Item> pending_;  // guarded by mu_
  bool closed_ = false;        // guarded by mu_
  std::string error_;          // the worker's, read after join
  std::thread worker_;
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
  std::string profile;  ///< the header's: "" (json) or "ros2"
  /// Empty, or why the file is read only up to a point (file: offset N: ...): a torn or
  /// damaged file's readable part is read.
  std::string problem;
};
/// Reads a json or ros2 run log, or the readable part of a torn one. Throws McapError (not an
/// MCAP file, a foreign profile) or InputError (a message that is not what its channel says).
RunLogReplay ReadRunLog(const std::filesystem::path& path);

/// What `log recover` did.
struct McapRecovery {
  McapFileInfo in;  ///< the input as read (complete = false: torn or damaged)
  std::uint64_t messages = 0, bytes = 0;
};
/// Writes the readable part of `in` (every schema, channel, attachment and message of its
/// completed chunks) to `out` as a whole, indexed MCAP file (atomically: a temporary file
/// renamed). Throws McapError when `in` is not an MCAP file.
McapRecovery RecoverMcap(const std::filesystem::path& in, const std::filesystem::path& out);

/// Base64 (RFC 4648, with padding), as JSON channels carry bytes.
std::string Base64(std::string_view bytes);

}  // namespace sv
