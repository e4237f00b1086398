// The ROS 1 side of the node (compiled as C++17: see ros_port.h).

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <thread>

#include "sonarvision/ros/ros_messages.h"

namespace sv::rosport {

// ---- messages --------------------------------------------------------------------------

geometry_msgs::Quaternion YawPitchQuaternion(double yaw_rad, double pitch_rad) {
  const double cy = std::cos(yaw_rad / 2), sy = std::sin(yaw_rad / 2);
  const double cp = std::cos(pitch_rad / 2), sp = std::sin(pitch_rad / 2);
  geometry_msgs::Quaternion q;  // q = q_z(yaw) * q_y(pitch)
  q.w = cy * cp;
  q.x = -sy * sp;
  q.y = cy * sp;
  q.z = sy * cp;
  return q;
}

sensor_msgs::Range ToRange(const RangeValue& v, const std::string& frame_id, ros::Time stamp) {
  sensor_msgs::Range m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.radiation_type = sensor_msgs::Range::ULTRASOUND;
  m.field_of_view = static_cast<float>(v.fov_rad);
  m.min_range = static_cast<float>(v.min_m);
  m.max_range = static_cast<float>(v.max_m);
  m.range = v.echo && std::isfinite(v.range_m) ? static_cast<float>(v.range_m)
                                               : std::numeric_limits<float>::infinity();
  return m;
}

nav_msgs::Odometry ToOdometry(const OdometryValue& v, ros::Time stamp) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp;
  m.header.frame_id = "odom";
  m.child_frame_id = "base_link";
  m.pose.pose.position.x = v.x_m;
  m.pose.pose.position.y = v.y_m;
  m.pose.pose.orientation = YawPitchQuaternion(v.heading_rad, 0);
  m.twist.twist.linear.x = v.forward_mps;
  m.twist.twist.angular.z = v.turn_radps;
  // Wheel odometry: certain of z, roll and pitch (planar), uncertain of the rest.
  for (int i : {0, 7}) m.pose.covariance[static_cast<std::size_t>(i)] = 0.01;
  for (int i : {14, 21, 28}) m.pose.covariance[static_cast<std::size_t>(i)] = 1e-6;
  m.pose.covariance[35] = 0.03;
  m.twist.covariance = m.pose.covariance;
  return m;
}

geometry_msgs::TransformStamped ToOdomTransform(const OdometryValue& v, ros::Time stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = "odom";
  t.child_frame_id = "base_link";
  t.transform.translation.x = v.x_m;
  t.transform.translation.y = v.y_m;
  t.transform.rotation = YawPitchQuaternion(v.heading_rad, 0);
  return t;
}

geometry_msgs::TransformStamped ToMountTransform(const Mount& m, ros::Time stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = "base_link";
  t.child_frame_id = m.frame_id;
  t.transform.translation.x = m.x_m;
  t.transform.translation.y = m.y_m;
  t.transform.translation.z = m.z_m;
  t.transform.rotation = YawPitchQuaternion(m.yaw_rad, m.pitch_rad);
  return t;
}

sensor_msgs::Image ToImage(const ImageValue& v, const std::string& frame_id, ros::Time stamp) {
  sensor_msgs::Image m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.height = static_cast<std::uint32_t>(v.height);
  m.width = static_cast<std::uint32_t>(v.width);
  m.encoding = "bgr8";
  m.is_bigendian = 0;
  m.step = static_cast<std::uint32_t>(v.width) * 3;
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (int y = 0; y < v.height; ++y)
    std::copy_n(v.bgr + static_cast<std::size_t>(y) * v.step_bytes, m.step,
                m.data.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * m.step));
  return m;
}

sensor_msgs::CompressedImage ToJpeg(const std::vector<std::uint8_t>& jpeg,
                                    const std::string& frame_id, ros::Time stamp) {
  sensor_msgs::CompressedImage m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.format = "bgr8; jpeg compressed bgr8";  // what image_transport's compressed plugin writes
  m.data = jpeg;
  return m;
}

geometry_msgs::PointStamped ToLandmarkPoint(const LandmarkValue& v, ros::Time stamp) {
  geometry_msgs::PointStamped p;
  p.header.stamp = stamp;
  p.header.frame_id = "base_link";
  p.point.x = v.x_m;
  p.point.y = v.y_m;
  return p;
}

namespace {

std_msgs::Float32MultiArray Labelled(const std::string& label, std::vector<float> data) {
  std_msgs::Float32MultiArray a;
  std_msgs::MultiArrayDimension d;
  d.label = label;
  d.size = static_cast<std::uint32_t>(data.size());
  d.stride = d.size;
  a.layout.dim.push_back(d);
  a.data = std::move(data);
  return a;
}

}  // namespace

std_msgs::Float32MultiArray ToLandmarkArray(const LandmarkValue& v) {
  return Labelled(
      "left_u,left_v,right_u,right_v,depth_m,range_m,single_circle,detected,lone_u,lone_v,"
      "lone_depth_m",
      {static_cast<float>(v.left_u), static_cast<float>(v.left_v), static_cast<float>(v.right_u),
       static_cast<float>(v.right_v), static_cast<float>(v.depth_m), static_cast<float>(v.range_m),
       v.single_circle ? 1.0f : 0.0f, v.source == "detected" ? 1.0f : 0.0f,
       static_cast<float>(v.lone_u), static_cast<float>(v.lone_v),
       static_cast<float>(v.lone_depth_m)});
}

std_msgs::Float32MultiArray ToDecisionArray(const DecisionValue& v) {
  std::vector<float> d = v.inputs;
  d.push_back(static_cast<float>(v.policy_turn_radps));
  d.push_back(static_cast<float>(v.forward_mps));
  d.push_back(static_cast<float>(v.turn_radps));
  d.push_back(v.safety_acted ? 1.0f : 0.0f);
  d.push_back(static_cast<float>(v.path_m));
  return Labelled("inputs[" + std::to_string(v.inputs.size()) +
                      "],policy_turn_radps,forward_mps,turn_radps,safety_acted,path_m",
                  std::move(d));
}

geometry_msgs::Twist ToTwist(double forward_mps, double turn_radps) {
  geometry_msgs::Twist t;
  t.linear.x = forward_mps;
  t.angular.z = turn_radps;
  return t;
}

std::optional<TwistValue> FromTwist(const geometry_msgs::Twist& t) {
  if (!std::isfinite(t.linear.x) || !std::isfinite(t.angular.z)) return std::nullopt;
  TwistValue v;
  v.forward_mps = t.linear.x;
  v.turn_radps = t.angular.z;
  return v;
}

// ---- the node ----------------------------------------------------------------------------

namespace {

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A private parameter of the expected type, or the default when it is not set; a parameter of
// another type is an error naming it (a typo must not silently become the default).
template <typename T>
void ReadParam(const ros::NodeHandle& pnh, const std::string& name, const char* what, T* value) {
  if (!pnh.hasParam(name)) return;
  T v{};
  if (!pnh.getParam(name, v))
    throw RosError("~" + name + ": expected " + what + " (see sonarvision_ros --help)");
  *value = v;
}

Parameters ReadParameters(const ros::NodeHandle& pnh) {
  Parameters p;
  ReadParam(pnh, "robot", "tcp:HOST:PORT or serial:/dev/X", &p.robot);
  ReadParam(pnh, "controller", "a controller name", &p.controller);
  ReadParam(pnh, "camera", "a camera source", &p.camera);
  ReadParam(pnh, "model", "a model file", &p.model);
  ReadParam(pnh, "bag", "a file name", &p.bag);
  ReadParam(pnh, "duration", "a number of seconds", &p.duration_s);
  ReadParam(pnh, "odom_rate", "a rate in Hz", &p.odom_rate_hz);
  ReadParam(pnh, "cmd_vel_timeout", "a number of seconds", &p.cmd_vel_timeout_s);
  ReadParam(pnh, "host_baud", "an integer 0..4 or -1", &p.host_baud);
  ReadParam(pnh, "jpeg_quality", "an integer 1..100", &p.jpeg_quality);
  auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (!std::isfinite(p.duration_s) || p.duration_s < 0) throw RosError("~duration: >= 0 s");
  if (!positive(p.odom_rate_hz) || p.odom_rate_hz > 1000) throw RosError("~odom_rate: (0, 1000]");
  if (!positive(p.cmd_vel_timeout_s)) throw RosError("~cmd_vel_timeout: > 0 s");
  if (p.jpeg_quality < 1 || p.jpeg_quality > 100) throw RosError("~jpeg_quality: 1..100");
  if (p.host_baud < -1 || p.host_baud > 4) throw RosError("~host_baud: -1..4");
  return p;
}

class RosNode final : public Node {
 public:
  explicit RosNode(Parameters p) : params_(std::move(p)), start_wall_(ros::Time::now()) {
    if (start_wall_.isZero()) start_wall_ = ros::Time(WallSeconds());
    tf_ = nh_.advertise<tf2_msgs::TFMessage>("tf", 50);
    tf_static_ = nh_.advertise<tf2_msgs::TFMessage>("tf_static", 1, /*latch=*/true);
    odom_ = nh_.advertise<nav_msgs::Odometry>("odom", 50);
    image_ = nh_.advertise<sensor_msgs::Image>("camera/image_raw", 2);
    jpeg_ = nh_.advertise<sensor_msgs::CompressedImage>("camera/image_raw/compressed", 2);
    landmark_ = nh_.advertise<geometry_msgs::PointStamped>("landmark", 10);
    landmark_image_ = nh_.advertise<std_msgs::Float32MultiArray>("landmark/image", 10);
    fusion_cmd_ = nh_.advertise<geometry_msgs::Twist>("fusion/cmd_vel", 10);
    fusion_inputs_ = nh_.advertise<std_msgs::Float32MultiArray>("fusion/inputs", 10);
    cmd_vel_ = nh_.subscribe("cmd_vel", 10, &RosNode::OnTwist, this);
    if (!params_.bag.empty()) {
      bag_path_ = params_.bag;
      try {
        bag_.open(bag_path_ + ".part", rosbag::bagmode::Write);
      } catch (const rosbag::BagException& e) {
        throw RosError("~bag: " + bag_path_ + ": " + e.what());
      }
      bag_open_ = true;
    }
    spinner_ = std::make_unique<ros::AsyncSpinner>(1);
    spinner_->start();
  }
  ~RosNode() override { Close(); }

  const Parameters& parameters() const override { return params_; }
  bool ok() const override { return ros::ok() && !closed_; }

  void SetMounts(const std::vector<Mount>& sonars, const Mount& camera) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      sonar_frames_.clear();
      for (const Mount& m : sonars) sonar_frames_.push_back(m.frame_id);
      camera_frame_ = camera.frame_id;
      range_pubs_.clear();
      for (std::size_t k = 0; k < sonars.size(); ++k)
        range_pubs_.push_back(
            nh_.advertise<sensor_msgs::Range>("sonar/range_" + std::to_string(k), 20));
    }
    tf2_msgs::TFMessage msg;
    for (const Mount& m : sonars) msg.transforms.push_back(ToMountTransform(m, start_wall_));
    msg.transforms.push_back(ToMountTransform(camera, start_wall_));
    tf_static_.publish(msg);
    Record("/tf_static", start_wall_, msg);
  }

  void PublishRange(const RangeValue& v) override {
    std::string frame;
    ros::Publisher pub;
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (v.transducer < 0 || static_cast<std::size_t>(v.transducer) >= range_pubs_.size()) return;
      frame = sonar_frames_[static_cast<std::size_t>(v.transducer)];
      pub = range_pubs_[static_cast<std::size_t>(v.transducer)];
    }
    const sensor_msgs::Range m = ToRange(v, frame, Stamp(v.stamp_s));
    pub.publish(m);
    Record("/sonar/range_" + std::to_string(v.transducer), m.header.stamp, m);
    ++counters_.ranges;
  }

  void PublishOdometry(const OdometryValue& v) override {
    const ros::Time t = Stamp(v.stamp_s);
    const nav_msgs::Odometry m = ToOdometry(v, t);
    odom_.publish(m);
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(ToOdomTransform(v, t));
    tf_.publish(tf);
    Record("/odom", t, m);
    Record("/tf", t, tf);
    ++counters_.odometry;
  }

  bool WantsRawImage() const override { return image_.getNumSubscribers() > 0; }
  bool WantsCompressedImage() const override { return bag_open_ || jpeg_.getNumSubscribers() > 0; }

  void PublishImage(const ImageValue& v) override {
    if (v.bgr == nullptr || v.width <= 0 || v.height <= 0) return;
    image_.publish(ToImage(v, CameraFrame(), Stamp(v.stamp_s)));
    ++counters_.images;  // raw images are not recorded: the bag keeps the JPEGs
  }

  void PublishJpeg(double stamp_s, const std::vector<std::uint8_t>& jpeg) override {
    const sensor_msgs::CompressedImage m = ToJpeg(jpeg, CameraFrame(), Stamp(stamp_s));
    jpeg_.publish(m);
    Record("/camera/image_raw/compressed", m.header.stamp, m);
    ++counters_.jpegs;
  }

  void PublishLandmark(const LandmarkValue& v) override {
    const ros::Time t = Stamp(v.stamp_s);
    const std_msgs::Float32MultiArray a = ToLandmarkArray(v);
    landmark_image_.publish(a);
    Record("/landmark/image", t, a);
    if (v.has_position) {
      const geometry_msgs::PointStamped p = ToLandmarkPoint(v, t);
      landmark_.publish(p);
      Record("/landmark", t, p);
    }
    ++counters_.landmarks;
  }

  void PublishDecision(const DecisionValue& v) override {
    const ros::Time t = Stamp(v.stamp_s);
    const geometry_msgs::Twist cmd = ToTwist(v.forward_mps, v.turn_radps);
    const std_msgs::Float32MultiArray a = ToDecisionArray(v);
    fusion_cmd_.publish(cmd);
    fusion_inputs_.publish(a);
    Record("/fusion/cmd_vel", t, cmd);
    Record("/fusion/inputs", t, a);
    ++counters_.decisions;
  }

  std::optional<TwistValue> LatestTwist(double timeout_s) override {
    std::lock_guard<std::mutex> lock(mu_);
    if (!twist_) return std::nullopt;
    TwistValue v = *twist_;
    v.age_s = WallSeconds() - twist_wall_s_;
    if (v.age_s > timeout_s) return std::nullopt;
    return v;
  }

  Counters counters() const override {
    Counters c;
    c.ranges = counters_.ranges;
    c.odometry = counters_.odometry;
    c.images = counters_.images;
    c.jpegs = counters_.jpegs;
    c.landmarks = counters_.landmarks;
    c.decisions = counters_.decisions;
    c.twists = counters_.twists;
    c.bad_twists = counters_.bad_twists;
    c.bag_messages = counters_.bag_messages;
    return c;
  }

  void Close() override {
    if (closed_.exchange(true)) return;
    if (spinner_) spinner_->stop();
    std::lock_guard<std::mutex> lock(bag_mu_);
    if (bag_open_) {
      bag_.close();
      bag_open_ = false;
      if (std::rename((bag_path_ + ".part").c_str(), bag_path_.c_str()) != 0)
        throw RosError("~bag: cannot rename " + bag_path_ + ".part to " + bag_path_);
    }
  }

 private:
  struct AtomicCounters {
    std::atomic<std::uint64_t> ranges{0}, odometry{0}, images{0}, jpegs{0}, landmarks{0},
        decisions{0}, twists{0}, bad_twists{0}, bag_messages{0};
  };

  ros::Time Stamp(double stamp_s) const {
    if (!std::isfinite(stamp_s) || stamp_s < 0) stamp_s = 0;
    return start_wall_ + ros::Duration(stamp_s);
  }

  std::string CameraFrame() {
    std::lock_guard<std::mutex> lock(mu_);
    return camera_frame_;
  }

  template <typename M>
  void Record(const std::string& topic, ros::Time t, const M& msg) {
    if (!bag_open_) return;
    std::lock_guard<std::mutex> lock(bag_mu_);
    if (!bag_open_) return;
    bag_.write(topic, t, msg);
    ++counters_.bag_messages;
  }

  void OnTwist(const geometry_msgs::Twist::ConstPtr& msg) {
    const std::optional<TwistValue> v = FromTwist(*msg);
    if (!v) {
      ++counters_.bad_twists;
      ROS_WARN_THROTTLE(5, "cmd_vel: a Twist with a NaN or infinite field, ignored");
      return;
    }
    std::lock_guard<std::mutex> lock(mu_);
    twist_ = v;
    twist_wall_s_ = WallSeconds();
    ++counters_.twists;
  }

  Parameters params_;
  ros::NodeHandle nh_;
  ros::Time start_wall_;
  ros::Publisher tf_, tf_static_, odom_, image_, jpeg_, landmark_, landmark_image_, fusion_cmd_,
      fusion_inputs_;
  ros::Subscriber cmd_vel_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;

  std::mutex mu_;
  std::vector<ros::Publisher> range_pubs_;  // guarded by mu_
  std::vector<std::string> sonar_frames_;   // guarded by mu_
  std::string camera_frame_ = "camera";     // guarded by mu_
  std::optional<TwistValue> twist_;         // guarded by mu_
  double twist_wall_s_ = 0;                 // guarded by mu_

  std::mutex bag_mu_;
  rosbag::Bag bag_;  // guarded by bag_mu_
  std::string bag_path_;
  std::atomic<bool> bag_open_{false}, closed_{false};
  AtomicCounters counters_;
};

}  // namespace

std::unique_ptr<Node> StartNode(int argc, char** argv, const std::string& name,
                                double master_wait_s) {
  // roscpp aborts the process when ROS_MASTER_URI is missing: say so in a line instead.
  const char* uri = std::getenv("ROS_MASTER_URI");
  if (uri == nullptr || *uri == '\0')
    throw RosError("ROS_MASTER_URI is not set (e.g. export ROS_MASTER_URI=http://127.0.0.1:11311)");
  // The node handles SIGINT and SIGTERM itself (it must finish its bag): no roscpp handler.
  ros::init(argc, argv, name, ros::init_options::NoRosout | ros::init_options::NoSigintHandler);
  const double end = WallSeconds() + master_wait_s;
  while (!ros::master::check()) {
    if (WallSeconds() > end) {
      throw RosError(std::string("no ROS master at ") + uri + " after " +
                     std::to_string(static_cast<int>(master_wait_s)) +
                     " s (start one with roscore or rosmaster --core)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ros::start();
  ros::NodeHandle pnh("~");
  return std::make_unique<RosNode>(ReadParameters(pnh));
}

}  // namespace sv::rosport
