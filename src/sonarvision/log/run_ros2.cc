// The ros2 profile: ROS 2's standard types in CDR, with ros2msg schemas and rosbag2's QoS
// metadata (docs/logging.md). The mapping follows the ROS 1 node (src/sonarvision/ros/).
#include <cmath>
#include <limits>

#include "sonarvision/log/cdr.h"
#include "sonarvision/log/ros2_msgs.h"
#include "sonarvision/log/run_channels.h"

namespace sv {
namespace {

// rosbag2's offered_qos_profiles (Humble's form): reliable, keep-all history unknown (3),
// volatile (2) or transient local (1) durability, no deadline, lifespan or lease.
std::string QosYaml(bool transient_local) {
  const char* kInfinite = "\n    sec: 9223372036\n    nsec: 854775807";
  return std::string("- history: 3\n  depth: 0\n  reliability: 1\n  durability: ") +
         (transient_local ? "1" : "2") + "\n  deadline:" + kInfinite + "\n  lifespan:" + kInfinite +
         "\n  liveliness: 1\n  liveliness_lease_duration:" + kInfinite +
         "\n  avoid_ros_namespace_conventions: false";
}

struct Quat {
  double x, y, z, w;
};
Quat YawPitch(double yaw_rad, double pitch_rad) {  // q_z(yaw) * q_y(pitch)
  const double cy = std::cos(yaw_rad / 2), sy = std::sin(yaw_rad / 2);
  const double cp = std::cos(pitch_rad / 2), sp = std::sin(pitch_rad / 2);
  return {-sy * sp, cy * sp, sy * cp, cy * cp};
}

CdrWriter& Vec3(CdrWriter& c, double x, double y, double z) { return c.F64(x).F64(y).F64(z); }
CdrWriter& Rotation(CdrWriter& c, const Quat& q) { return c.F64(q.x).F64(q.y).F64(q.z).F64(q.w); }

// One geometry_msgs/TransformStamped.
void Transform(CdrWriter& c, double t, const char* parent, const std::string& child, double x,
               double y, double z, const Quat& q) {
  c.Header(t, parent).Str(child);
  Vec3(c, x, y, z);
  Rotation(c, q);
}

// A std_msgs/Float32MultiArray with one labelled dimension.
std::string Labelled(const std::string& label, const std::vector<float>& data) {
  CdrWriter c;
  c.U32(1).Str(label).U32(static_cast<std::uint32_t>(data.size()));
  c.U32(static_cast<std::uint32_t>(data.size())).U32(0);  // stride, data_offset
  c.U32(static_cast<std::uint32_t>(data.size()));
  for (float v : data) c.F32(v);
  return c.Done();
}

std::uint8_t Ros2Level(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return 10;
    case LogLevel::kInfo:
      return 20;
    case LogLevel::kWarning:
      return 30;
    case LogLevel::kError:
      return 40;
    default:
      return 20;
  }
}

class Ros2Encoder final : public RunEncoder {
 public:
  Ros2Encoder(const RunLogScene& scene, const RunEncoderOptions& options)
      : rig_(scene.rig), options_(options) {
    AddChannels();
  }
  void Start(MessageSink& out) override;
  void Pose(double t, const Pose2& p, MessageSink& out) override;
  void Odometry(double t, const OdometryReading& o, MessageSink& out) override;
  void Range(double t, const RangeReading& r, MessageSink& out) override;
  void Filtered(double t, const RangeFix& f, MessageSink& out) override;
  void Jpeg(double t, std::string_view jpeg, MessageSink& out) override;
  void Landmark(double t, const LandmarkFix& f, MessageSink& out) override;
  void Fusion(double t, const FusionStep& s, MessageSink& out) override;
  void Command(double t, const DriveCommand& c, MessageSink& out) override;
  void Event(double t, LogLevel level, const std::string& name, const std::string& message,
             MessageSink& out) override;

 private:
  void AddChannels();
  std::size_t Channel(const std::string& topic, const std::string& type, bool latched = false) {
    return AddChannel({topic,
                       type,
                       "ros2msg",
                       Ros2MessageDefinition(type),
                       "cdr",
                       {{"offered_qos_profiles", QosYaml(latched)}}});
  }
  std::string Log(double t, std::uint8_t level, const std::string& name, const std::string& msg);
  struct Ids {
    std::size_t tf_static, tf, odom, pose, filtered, image, camera_info, landmark, landmark_image,
        fusion_inputs, fusion_cmd, cmd, rosout;
    std::vector<std::size_t> ranges;
  };
  RunLogRig rig_;
  RunEncoderOptions options_;
  Ids ch_{};
  std::vector<std::string> sonar_frames_;  // "sonar_0" ...
};

void Ros2Encoder::AddChannels() {
  ch_.tf_static = Channel("/tf_static", "tf2_msgs/msg/TFMessage", true);
  ch_.tf = Channel("/tf", "tf2_msgs/msg/TFMessage");
  ch_.odom = Channel("/odom", "nav_msgs/msg/Odometry");
  ch_.pose = Channel("/robot/pose", "geometry_msgs/msg/PoseStamped");
  for (std::size_t k = 0; k < rig_.sonars.size(); ++k) {
    ch_.ranges.push_back(Channel("/sonar/range_" + std::to_string(k), "sensor_msgs/msg/Range"));
    sonar_frames_.push_back("sonar_" + std::to_string(k));
  }
  ch_.filtered = Channel("/sonar/filtered", "std_msgs/msg/Float32MultiArray");
  ch_.image = Channel("/camera/image/compressed", "sensor_msgs/msg/CompressedImage");
  ch_.camera_info = Channel("/camera/camera_info", "sensor_msgs/msg/CameraInfo");
  ch_.landmark = Channel("/landmark", "geometry_msgs/msg/PointStamped");
  ch_.landmark_image = Channel("/landmark/image", "std_msgs/msg/Float32MultiArray");
  ch_.fusion_inputs = Channel("/fusion/inputs", "std_msgs/msg/Float32MultiArray");
  ch_.fusion_cmd = Channel("/fusion/cmd_vel", "geometry_msgs/msg/Twist");
  ch_.cmd = Channel("/cmd_vel", "geometry_msgs/msg/Twist");
  ch_.rosout = Channel("/rosout", "rcl_interfaces/msg/Log");
}

void Ros2Encoder::Start(MessageSink& out) {
  // base_link -> camera and sonar_0 ... sonar_K-1, once (latched).
  CdrWriter c;
  c.U32(static_cast<std::uint32_t>(rig_.sonars.size() + 1));
  Transform(c, 0, "base_link", "camera", rig_.camera_forward_m, 0, rig_.camera_height_m,
            YawPitch(0, -rig_.camera_pitch_rad));
  for (std::size_t k = 0; k < rig_.sonars.size(); ++k) {
    const TransducerPose& s = rig_.sonars[k];
    Transform(c, 0, "base_link", "sonar_" + std::to_string(k), s.position_m.x, s.position_m.y,
              rig_.sonar_height_m, YawPitch(s.heading_rad, 0));
  }
  out.Put(ch_.tf_static, 0, c.Done());
}

void Ros2Encoder::Pose(double t, const Pose2& p, MessageSink& out) {
  CdrWriter c;
  c.Header(t, options_.pose_frame);
  Vec3(c, p.x_m, p.y_m, 0);
  Rotation(c, YawPitch(p.heading_rad, 0));
  out.Put(ch_.pose, LogTimeNs(t), c.Done());
}

void Ros2Encoder::Odometry(double t, const OdometryReading& o, MessageSink& out) {
  const Quat q = YawPitch(o.pose.heading_rad, 0);
  CdrWriter tf;
  tf.U32(1);
  Transform(tf, t, "odom", "base_link", o.pose.x_m, o.pose.y_m, 0, q);
  out.Put(ch_.tf, LogTimeNs(t), tf.Done());
  // Wheel odometry: certain of z, roll and pitch (planar), uncertain of the rest.
  double cov[36] = {};
  cov[0] = cov[7] = 0.01;
  cov[14] = cov[21] = cov[28] = 1e-6;
  cov[35] = 0.03;
  CdrWriter c;
  c.Header(t, "odom").Str("base_link");
  Vec3(c, o.pose.x_m, o.pose.y_m, 0);
  Rotation(c, q);
  for (double v : cov) c.F64(v);
  Vec3(c, o.forward_mps, 0, 0);
  Vec3(c, 0, 0, o.turn_radps);
  for (double v : cov) c.F64(v);
  out.Put(ch_.odom, LogTimeNs(t), c.Done());
}

void Ros2Encoder::Range(double t, const RangeReading& r, MessageSink& out) {
  if (r.transducer < 0 || static_cast<std::size_t>(r.transducer) >= ch_.ranges.size()) return;
  CdrWriter c;
  c.Header(t, sonar_frames_[static_cast<std::size_t>(r.transducer)]).U8(0);  // ULTRASOUND
  c.F32(static_cast<float>(rig_.sonar_fov_rad))
      .F32(static_cast<float>(rig_.sonar_min_m))
      .F32(static_cast<float>(rig_.sonar_max_m));
  // No echo: +inf (REP 117).
  c.F32(r.echo && std::isfinite(r.range_m) ? static_cast<float>(r.range_m)
                                           : std::numeric_limits<float>::infinity());
  out.Put(ch_.ranges[static_cast<std::size_t>(r.transducer)], LogTimeNs(t), c.Done());
}

void Ros2Encoder::Filtered(double t, const RangeFix& f, MessageSink& out) {
  std::vector<float> d;
  for (double r : f.range_m) d.push_back(static_cast<float>(r));
  for (bool v : f.valid) d.push_back(v ? 1.0f : 0.0f);
  out.Put(ch_.filtered, LogTimeNs(t),
          Labelled("range_m[" + std::to_string(f.range_m.size()) + "],valid[" +
                       std::to_string(f.valid.size()) + "]",
                   d));
}

void Ros2Encoder::Jpeg(double t, std::string_view jpeg, MessageSink& out) {
  CdrWriter c;
  c.Header(t, "camera").Str("jpeg").Bytes(jpeg);
  out.Put(ch_.image, LogTimeNs(t), c.Done());
  // The pinhole model, undistorted: K, R = I, P = [K | 0].
  const double f = rig_.focal_px, cx = rig_.cx_px, cy = rig_.cy_px;
  CdrWriter i;
  i.Header(t, "camera").U32(static_cast<std::uint32_t>(rig_.image_height));
  i.U32(static_cast<std::uint32_t>(rig_.image_width)).Str("plumb_bob").U32(5);
  for (int k = 0; k < 5; ++k) i.F64(0);
  for (double v : {f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0}) i.F64(v);
  for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}) i.F64(v);
  for (double v : {f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0}) i.F64(v);
  i.U32(0).U32(0).U32(0).U32(0).U32(0).U32(0).Bool(false);  // binning, an empty ROI
  out.Put(ch_.camera_info, LogTimeNs(t), i.Done());
}

void Ros2Encoder::Landmark(double t, const LandmarkFix& f, MessageSink& out) {
  out.Put(
      ch_.landmark_image, LogTimeNs(t),
      Labelled("left_u,left_v,right_u,right_v,depth_m,range_m,single_circle,detected,lone_u,"
               "lone_v,lone_depth_m",
               {static_cast<float>(f.left_uv.x), static_cast<float>(f.left_uv.y),
                static_cast<float>(f.right_uv.x), static_cast<float>(f.right_uv.y),
                static_cast<float>(f.depth_m), static_cast<float>(f.range_m),
                f.single_circle ? 1.0f : 0.0f, f.source == LandmarkSource::kDetected ? 1.0f : 0.0f,
                static_cast<float>(f.lone_uv.x), static_cast<float>(f.lone_uv.y),
                static_cast<float>(f.lone_depth_m)}));
  if (!(f.range_m > 0)) return;
  // u is right-positive: the bearing (left-positive) is -atan(u).
  const double bearing = -std::atan(0.5 * (f.left_uv.x + f.right_uv.x));
  CdrWriter c;
  c.Header(t, "base_link");
  Vec3(c, rig_.camera_forward_m + f.range_m * std::cos(bearing), f.range_m * std::sin(bearing), 0);
  out.Put(ch_.landmark, LogTimeNs(t), c.Done());
}

void Ros2Encoder::Fusion(double t, const FusionStep& s, MessageSink& out) {
  std::vector<float> d(s.inputs.begin(), s.inputs.end());
  const double path = std::isfinite(s.path_m) ? s.path_m : 99.0;
  for (double v : {s.policy_turn_radps, s.command.forward_mps, s.command.turn_radps,
                   s.safety_acted ? 1.0 : 0.0, path})
    d.push_back(static_cast<float>(v));
  out.Put(ch_.fusion_inputs, LogTimeNs(t),
          Labelled("inputs[" + std::to_string(s.inputs.size()) +
                       "],policy_turn_radps,forward_mps,turn_radps,safety_acted,path_m",
                   d));
  CdrWriter c;
  Vec3(c, s.command.forward_mps, 0, 0);
  Vec3(c, 0, 0, s.command.turn_radps);
  out.Put(ch_.fusion_cmd, LogTimeNs(t), c.Done());
  if (s.safety_acted)
    out.Put(ch_.rosout, LogTimeNs(t),
            Log(t, 30, "safety",
                "the safety layer overrode the policy (path " + std::to_string(path) + " m)"));
}

void Ros2Encoder::Command(double t, const DriveCommand& cmd, MessageSink& out) {
  CdrWriter c;
  Vec3(c, cmd.forward_mps, 0, 0);
  Vec3(c, 0, 0, cmd.turn_radps);
  out.Put(ch_.cmd, LogTimeNs(t), c.Done());
}

std::string Ros2Encoder::Log(double t, std::uint8_t level, const std::string& name,
                             const std::string& msg) {
  CdrWriter c;
  c.Time(t).U8(level).Str(name).Str(msg).Str("").Str("").U32(0);
  return c.Done();
}

void Ros2Encoder::Event(double t, LogLevel level, const std::string& name,
                        const std::string& message, MessageSink& out) {
  out.Put(ch_.rosout, LogTimeNs(t), Log(t, Ros2Level(level), name, message));
}

}  // namespace

std::unique_ptr<RunEncoder> MakeRos2RunEncoder(const RunLogScene& scene,
                                               const RunEncoderOptions& options) {
  return std::make_unique<Ros2Encoder>(scene, options);
}

}  // namespace sv
