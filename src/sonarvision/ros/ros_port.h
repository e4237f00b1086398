#pragma once
// The ROS 1 side of the `sonarvision_ros` node, behind a header of plain C++17 values.
//
// Debian 12's ROS 1 message headers do not compile as C++20 (they use
// std::allocator<void>::rebind, gone in C++20) while the rest of sonarvision is C++20, so
// everything roscpp and rosbag lives in ros_port.cc, compiled as C++17, and the node hands it
// plain values: this header includes neither ROS nor any other sonarvision header.
//
// What the port speaks (names relative to the node's namespace; `~` is the node's own):
//   sonar/range_K        sensor_msgs/Range, one topic per transducer K = 0..7 (frame sonar_K)
//   odom                 nav_msgs/Odometry (odom -> base_link), and the same transform on tf
//   tf_static            base_link -> sonar_K and -> camera, once, latched
//   camera/image_raw     sensor_msgs/Image (bgr8), built only while someone listens
//   camera/image_raw/compressed  sensor_msgs/CompressedImage (jpeg)
//   landmark             geometry_msgs/PointStamped: the landmark's centre in base_link
//   landmark/image       std_msgs/Float32MultiArray: u/v of both circles, depth, range, ...
//   fusion/cmd_vel       geometry_msgs/Twist: what the fusion controller sent (fusion mode)
//   fusion/inputs        std_msgs/Float32MultiArray: the MLP's 36 inputs and its output
//   cmd_vel (subscribed) geometry_msgs/Twist: drives the robot in teleop mode
//
// @code
//   auto node = rosport::StartNode(argc, argv, "sonarvision", 10.0);
//   node->SetMounts(sonars, camera);
//   while (node->ok()) { node->PublishRange(...); ... node->LatestTwist(0.5); }
//   node->Close();  // the bag, if any, renamed into place
// @endcode

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sv::rosport {

/// The node's parameters, read from its private namespace (`_robot:=...` on the command line).
struct Parameters {
  std::string robot = "tcp:127.0.0.1:8101";  ///< tcp:HOST:PORT or serial:/dev/X[@BAUD]
  std::string controller = "teleop";         ///< teleop, fusion, sonar-only, vision-only, teacher
  std::string camera;                        ///< the robot's camera source ("": none)
  std::string model;                         ///< the fusion MLP's model file
  std::string bag;                           ///< non-empty: record what is published here
  double duration_s = 0.0;                   ///< 0: until shut down
  double odom_rate_hz = 20.0;
  double cmd_vel_timeout_s = 0.5;  ///< teleop: stop when no Twist came for this long
  int host_baud = -1;              ///< Pioneer: HOSTBAUD index after connecting (-1: no)
  int jpeg_quality = 90;
};

/// Where a sensor sits on the robot (base_link: x forward, y left, z up).
struct Mount {
  std::string frame_id;
  double x_m = 0, y_m = 0, z_m = 0, yaw_rad = 0, pitch_rad = 0;
};

struct RangeValue {
  int transducer = 0;
  double stamp_s = 0;  ///< the run's time (see Node::Stamp)
  double range_m = 0;
  bool echo = true;  ///< false: no echo (range_m is the maximum)
  double min_m = 0.1, max_m = 5.0, fov_rad = 0.5236;
};

struct OdometryValue {
  double stamp_s = 0;
  double x_m = 0, y_m = 0, heading_rad = 0, forward_mps = 0, turn_radps = 0;
};

struct ImageValue {
  double stamp_s = 0;
  int width = 0, height = 0;
  const std::uint8_t* bgr = nullptr;  ///< rows of width*3 bytes, `step_bytes` apart
  std::size_t step_bytes = 0;
};

struct LandmarkValue {
  double stamp_s = 0;
  std::string source;  ///< "detected" or "predicted"
  bool single_circle = false;
  double lone_u = 0, lone_v = 0, lone_depth_m = -1;  ///< the single circle, its depth by its size
  double left_u = 0, left_v = 0, right_u = 0, right_v = 0;  ///< normalised image coordinates
  double depth_m = -1, range_m = -1;
  bool has_position = false;  ///< range known: x_m, y_m is the centre in base_link
  double x_m = 0, y_m = 0;
};

struct DecisionValue {
  double stamp_s = 0;
  double forward_mps = 0, turn_radps = 0;  ///< the command sent
  double policy_turn_radps = 0;            ///< the MLP's (or the policy's) turn
  bool safety_acted = false, ranges_fresh = false, landmark_fresh = false;
  double path_m = 0;
  std::vector<float> inputs;  ///< the 36 encoded inputs
};

struct TwistValue {
  double forward_mps = 0, turn_radps = 0;
  double age_s = 0;  ///< wall seconds since it arrived
};

struct Counters {
  std::uint64_t ranges = 0, odometry = 0, images = 0, jpegs = 0, landmarks = 0, decisions = 0;
  std::uint64_t twists = 0, bad_twists = 0;  ///< received; bad: NaN or infinite fields
  std::uint64_t bag_messages = 0;
};

/// A ROS failure the node reports in one line (no master, a bag that cannot be written...).
class RosError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Node {
 public:
  virtual ~Node() = default;
  virtual const Parameters& parameters() const = 0;
  /// False once ROS shuts the node down (SIGINT, rosnode kill, the master gone).
  virtual bool ok() const = 0;
  /// The sensors' mounts, published once on tf_static (latched) and used as frame ids.
  virtual void SetMounts(const std::vector<Mount>& sonars, const Mount& camera) = 0;
  virtual void PublishRange(const RangeValue& v) = 0;
  virtual void PublishOdometry(const OdometryValue& v) = 0;
  /// True when a raw image would be read (a subscriber, or a bag records it).
  virtual bool WantsRawImage() const = 0;
  virtual bool WantsCompressedImage() const = 0;
  virtual void PublishImage(const ImageValue& v) = 0;
  virtual void PublishJpeg(double stamp_s, const std::vector<std::uint8_t>& jpeg) = 0;
  virtual void PublishLandmark(const LandmarkValue& v) = 0;
  virtual void PublishDecision(const DecisionValue& v) = 0;
  /// The newest valid Twist from cmd_vel, or nothing if none came within `timeout_s`.
  virtual std::optional<TwistValue> LatestTwist(double timeout_s) = 0;
  virtual Counters counters() const = 0;
  /// Finishes the bag (written as FILE.part, renamed to FILE) and shuts the node down.
  virtual void Close() = 0;
};

/// ros::init with the command line (remappings, `_param:=value`, `__name:=`), then waits up to
/// `master_wait_s` for the master and reads the parameters. Throws RosError naming
/// ROS_MASTER_URI when no master answers, or the parameter that is malformed.
std::unique_ptr<Node> StartNode(int argc, char** argv, const std::string& name,
                                double master_wait_s);

}  // namespace sv::rosport
