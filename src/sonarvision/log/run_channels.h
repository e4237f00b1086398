#pragma once
// The channels of a run log, defined once per profile, and the encoders that turn a run's
// values into their messages. A profile is a set of channels (topic, schema name, schema
// encoding, schema text, message encoding, metadata) and an encoder; RunLog writes them to an
// MCAP file, and anything else that publishes a run (a live viewer's server) can advertise the
// same table and send the same bytes.
//
//   json  Foxglove's JSON channels (jsonschema schemas, foxglove.* types where one fits, sv.*
//         elsewhere); the default.
//   ros2  ROS 2's standard types (ros2msg schemas, CDR messages), as rosbag2 writes them.
//
// @code
//   auto enc = MakeRunEncoder(LogProfile::kRos2, scene, {});
//   for (const ChannelSpec& c : enc->channels()) Advertise(c);
//   enc->Range(t_s, reading, sink);   // sink.Put(channel index, log time, bytes)
// @endcode

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sonarvision/fusion/fusion_processor.h"
#include "sonarvision/fusion/observation.h"
#include "sonarvision/log/run_log_scene.h"
#include "sonarvision/robot/robot.h"

namespace sv {

enum class LogProfile { kJson, kRos2 };

/// "json" or "ros2"; anything else throws InputError naming `flag`.
LogProfile ParseLogProfile(const std::string& name, const std::string& flag = "--log-profile");
/// The MCAP header's profile: "" for json (no well-known profile), "ros2".
std::string McapProfileName(LogProfile profile);
std::string ToString(LogProfile profile);

/// One channel: what an MCAP Channel and its Schema record say.
struct ChannelSpec {
  std::string topic, schema_name, schema_encoding, schema, message_encoding;
  std::map<std::string, std::string> metadata;
};

/// Where an encoder's messages go. `channel` indexes RunEncoder::channels().
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual void Put(std::size_t channel, std::uint64_t log_time_ns, std::string_view data) = 0;
  /// The end of a batch of Put() calls: a sink that holds messages to pass them on together
  /// (one wake-up of its own thread per batch) passes them on now.
  virtual void Flush() {}
};

/// Severity of an event, as the run names it ("debug", "info", "warning", "error").
enum class LogLevel { kUnknown, kDebug, kInfo, kWarning, kError };
LogLevel ParseLogLevel(const std::string& level);

struct RunEncoderOptions {
  std::string pose_frame = "world";  ///< the pose's frame: "world" (truth) or "odom"
};

/// Turns a run's values into messages on the profile's channels. Not thread-safe.
class RunEncoder {
 public:
  virtual ~RunEncoder() = default;
  const std::vector<ChannelSpec>& channels() const { return channels_; }
  /// The messages at t = 0: the world's scene, the static transforms, the camera's calibration.
  virtual void Start(MessageSink& out) = 0;
  virtual void Pose(double t_s, const Pose2& pose, MessageSink& out) = 0;
  virtual void Odometry(double t_s, const OdometryReading& o, MessageSink& out) = 0;
  virtual void Range(double t_s, const RangeReading& r, MessageSink& out) = 0;
  virtual void Filtered(double t_s, const RangeFix& fix, MessageSink& out) = 0;
  /// A camera frame, already JPEG-compressed.
  virtual void Jpeg(double t_s, std::string_view jpeg, MessageSink& out) = 0;
  virtual void Landmark(double t_s, const LandmarkFix& fix, MessageSink& out) = 0;
  virtual void Fusion(double t_s, const FusionStep& step, MessageSink& out) = 0;
  virtual void Command(double t_s, const DriveCommand& cmd, MessageSink& out) = 0;
  virtual void Event(double t_s, LogLevel level, const std::string& name,
                     const std::string& message, MessageSink& out) = 0;

 protected:
  /// Appends a channel, returning its index.
  std::size_t AddChannel(ChannelSpec spec);
  std::vector<ChannelSpec> channels_;
};

std::unique_ptr<RunEncoder> MakeRunEncoder(LogProfile profile, const RunLogScene& scene,
                                           const RunEncoderOptions& options);
/// The JSON profile's encoder (run_json.cc).
std::unique_ptr<RunEncoder> MakeJsonRunEncoder(const RunLogScene& scene,
                                               const RunEncoderOptions& options);
/// The ros2 profile's encoder (run_ros2.cc).
std::unique_ptr<RunEncoder> MakeRos2RunEncoder(const RunLogScene& scene,
                                               const RunEncoderOptions& options);

/// The profile's channel table, as MakeRunEncoder's encoder has it (for a live view's server,
/// which advertises the channels before the run starts).
std::vector<ChannelSpec> RunChannelTable(LogProfile profile, const RunLogScene& scene,
                                         const RunEncoderOptions& options);

/// Log time in nanoseconds of a run time in seconds (negative times are 0).
std::uint64_t LogTimeNs(double t_s);

}  // namespace sv
