// sonarvision_ros: a ROS 1 node that runs a Pioneer (over ARCOS: a robot, MobileSim or
// `sonarvision sim serve`) through sonarvision and speaks standard messages (the topics are
// listed in src/sonarvision/ros/ros_port.h and `sonarvision_ros --help`). In teleop mode a
// Twist on cmd_vel drives the robot; with `_controller:=fusion` the paper's controller
// (processors A, B and C) drives and publishes what it decided. It links no simulator code.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <thread>

#include "interrupt.h"
#include "sonarvision/core/error.h"
#include "sonarvision/drivers/byte_stream.h"
#include "sonarvision/drivers/camera_source.h"
#include "sonarvision/drivers/event_log.h"
#include "sonarvision/drivers/pioneer.h"
#include "sonarvision/fusion/controller.h"
#include "sonarvision/fusion/profile.h"
#include "sonarvision/ros/ros_port.h"

namespace sv {
namespace {

constexpr const char* kHelp =
    R"(sonarvision_ros: a ROS 1 node for a Pioneer with a camera

Usage: sonarvision_ros [_param:=value ...] [ROS remappings]
  (needs a master: ROS_MASTER_URI, e.g. `rosmaster --core -p 11311 &`)

Parameters (private, ~name):
  _robot:=tcp:HOST:PORT      a Pioneer over ARCOS: a robot's TCP bridge, MobileSim, or
                             `sonarvision sim serve` (default tcp:127.0.0.1:8101)
  _robot:=serial:/dev/ttyS0[@BAUD]   a Pioneer on a serial line
  _controller:=teleop        cmd_vel drives (default); or fusion, sonar-only, vision-only,
                             teacher: the controller drives and publishes its decisions
  _model:=FILE               the MLP of fusion/sonar-only/vision-only (default data/models)
  _camera:=SRC               the robot's camera: v4l2:/dev/video0, mjpeg:HOST:PORT, file:F
  _duration:=0               stop after this many seconds (0: until SIGINT)
  _odom_rate:=20             odometry and tf rate (Hz)
  _cmd_vel_timeout:=0.5      teleop: stop when no Twist came for this long (s)
  _bag:=FILE.bag             record what is published (JPEG images, not raw ones)
  _host_baud:=-1  _jpeg_quality:=90
Options: --master-wait S (how long to wait for the master, default 10 s),
  --profile NAME|FILE (the controller profile: default, paper or a YAML file),
  --set KEY=VALUE (one profile key, repeatable), --help
A simulated robot: `sonarvision sim serve --world builtin:door --camera-port 8201`, then
  _robot:=tcp:127.0.0.1:8101 _camera:=mjpeg:127.0.0.1:8201

Publishes: sonar/range_0..7 (sensor_msgs/Range, frames sonar_0..7: +90, +50, +30, +10, -10,
  -30, -50, -90 deg), odom (nav_msgs/Odometry), tf (odom->base_link), tf_static (base_link->
  sonar_K, camera), camera/image_raw (sensor_msgs/Image bgr8), camera/image_raw/compressed
  (sensor_msgs/CompressedImage), landmark (geometry_msgs/PointStamped), landmark/image
  (std_msgs/Float32MultiArray), fusion/cmd_vel (geometry_msgs/Twist), fusion/inputs
  (std_msgs/Float32MultiArray: the 36 MLP inputs, the turn, the command).
Subscribes: cmd_vel (geometry_msgs/Twist; NaN or infinite fields are ignored).
)";

// The robot the node runs: a Pioneer over its link, and its camera when one is given.
class RobotSession {
 public:
  explicit RobotSession(const rosport::Parameters& p) {
    if (p.robot.rfind("tcp:", 0) != 0 && p.robot.rfind("serial:", 0) != 0)
      throw InputError("~robot: expected tcp:HOST:PORT or serial:/dev/X[@BAUD], got '" + p.robot +
                       "' (a simulated robot: `sonarvision sim serve`, then its tcp: port)");
    std::unique_ptr<ByteStream> link;
    try {
      link = OpenLink(p.robot);
    } catch (const IoError& e) {
      throw InputError(std::string("~robot: ") + e.what());  // it names the link
    }
    PioneerConfig pc;
    pc.host_baud = p.host_baud;
    pioneer_ = std::make_unique<PioneerDriver>(std::move(link), wall_, pc, &events_);
    std::cerr << "sonarvision_ros: connected to " << pioneer_->identity().name << " ("
              << pioneer_->identity().subclass << ") on " << p.robot << "\n";
    if (!p.camera.empty()) camera_ = OpenCameraSource(p.camera, wall_);
    frames_ = std::make_unique<CameraWithOdometry>(camera_.get(), *pioneer_);
  }

  RobotInterface& robot() { return *pioneer_; }
  FrameSource& frames() { return *frames_; }
  const Clock& clock() const { return wall_; }
  std::string fault() const { return pioneer_->fault(); }
  void Close() {
    pioneer_->Drive({});
    pioneer_->Close();
  }

 private:
  WallClock wall_;
  MemoryEventLog events_;
  std::unique_ptr<PioneerDriver> pioneer_;
  std::unique_ptr<CameraSource> camera_;
  std::unique_ptr<CameraWithOdometry> frames_;
};

// The robot as the controller (or the teleop loop) sees it: every reading and frame it takes
// is published on its way through.
class PublishingRobot final : public RangeSource, public FrameSource, public DriveSink {
 public:
  PublishingRobot(RobotSession& s, rosport::Node& node) : s_(s), node_(node) {}
  std::vector<RangeReading> TakeRanges() override {
    std::vector<RangeReading> r = s_.robot().TakeRanges();
    for (const RangeReading& x : r) {
      rosport::RangeValue v;
      v.transducer = x.transducer;
      v.stamp_s = ToSeconds(x.stamp);
      v.range_m = x.range_m;
      v.echo = x.echo;
      v.max_m = s_.robot().MaxRange_m();
      node_.PublishRange(v);
    }
    return r;
  }
  const std::vector<TransducerPose>& Transducers() const override {
    return s_.robot().Transducers();
  }
  double MaxRange_m() const override { return s_.robot().MaxRange_m(); }
  std::optional<CameraFrame> TakeFrame() override {
    std::optional<CameraFrame> f = s_.frames().TakeFrame();
    if (f && f->image.width > 0) Publish(*f);
    return f;
  }
  void Drive(const DriveCommand& cmd) override { s_.robot().Drive(cmd); }

 private:
  void Publish(CameraFrame& f) {
    const double t = ToSeconds(f.stamp);
    if (node_.WantsRawImage())
      node_.PublishImage({t, f.image.width, f.image.height, f.image.data.data(),
                          static_cast<std::size_t>(f.image.width) * 3});
    if (node_.WantsCompressedImage()) {
      const cv::Mat mat(f.image.height, f.image.width, CV_8UC3, f.image.data.data());
      std::vector<std::uint8_t> jpeg;
      cv::imencode(".jpg", mat, jpeg, {cv::IMWRITE_JPEG_QUALITY, node_.parameters().jpeg_quality});
      node_.PublishJpeg(t, jpeg);
    }
  }
  RobotSession& s_;
  rosport::Node& node_;
};

/// A fix worth publishing: the landmark seen (or predicted), or one of its circles alone.
bool Publishable(const LandmarkFix& f) { return f.seen() || f.single_circle; }

rosport::LandmarkValue ToValue(const LandmarkFix& f, double camera_forward_m) {
  rosport::LandmarkValue v;
  v.stamp_s = ToSeconds(f.stamp);
  v.source = ToString(f.source);
  v.single_circle = f.single_circle;
  v.lone_u = f.lone_uv.x;
  v.lone_v = f.lone_uv.y;
  v.lone_depth_m = f.lone_depth_m;
  v.left_u = f.left_uv.x;
  v.left_v = f.left_uv.y;
  v.right_u = f.right_uv.x;
  v.right_v = f.right_uv.y;
  v.depth_m = f.depth_m;
  v.range_m = f.range_m;
  if (f.range_m > 0) {  // u is right-positive: the bearing (left-positive) is -atan(u)
    const double bearing = -std::atan(0.5 * (f.left_uv.x + f.right_uv.x));
    v.has_position = true;
    v.x_m = camera_forward_m + f.range_m * std::cos(bearing);
    v.y_m = f.range_m * std::sin(bearing);
  }
  return v;
}

rosport::DecisionValue ToValue(const FusionStep& s, TimePoint stamp) {
  rosport::DecisionValue v;
  v.stamp_s = ToSeconds(stamp);
  v.forward_mps = s.command.forward_mps;
  v.turn_radps = s.command.turn_radps;
  v.policy_turn_radps = s.policy_turn_radps;
  v.safety_acted = s.safety_acted;
  v.ranges_fresh = s.ranges_fresh;
  v.landmark_fresh = s.landmark_fresh;
  v.path_m = std::isfinite(s.path_m) ? s.path_m : -1.0;
  v.inputs.assign(s.inputs.begin(), s.inputs.end());
  return v;
}

std::vector<rosport::Mount> SonarMounts(const std::vector<TransducerPose>& ring) {
  std::vector<rosport::Mount> m;
  for (std::size_t k = 0; k < ring.size(); ++k)
    m.push_back({"sonar_" + std::to_string(k), ring[k].position_m.x, ring[k].position_m.y, 0.22,
                 ring[k].heading_rad, 0.0});
  return m;
}

// The node's loop: the controller (or the teleop Twist) drives the robot; what it decided, the
// landmark and the odometry go out as they come.
class Bridge {
 public:
  Bridge(rosport::Node& node, const ControllerProfile& profile)
      : node_(node),
        p_(node.parameters()),
        teleop_(p_.controller == "teleop"),
        nav_(teleop_ ? std::nullopt  // a bad name or model is said before connecting
                     : std::optional(MakeNavController(p_.controller, p_.model, profile))),
        session_(p_),
        robot_(session_, node),
        a_(VisionConfigForCamera(profile.vision, camera_)) {
    node.SetMounts(SonarMounts(robot_.Transducers()),
                   {"camera", camera_.forward_m, 0.0, camera_.height_m, 0.0, -camera_.pitch_rad});
    if (teleop_) return;
    live_ = std::make_unique<RealtimeController>(
        *nav_, profile, camera_, RealtimeLinks{session_.clock(), robot_, robot_, robot_});
    live_->runner().Start();
  }

  int Run() {
    std::cerr << "sonarvision_ros: " << p_.robot << ", controller " << p_.controller
              << (p_.bag.empty() ? "" : ", recording " + p_.bag) << "\n";
    const std::atomic<bool>& interrupted = cli::InterruptFlag();
    std::string fault;
    while (node_.ok() && !interrupted) {
      const double now_s = ToSeconds(session_.clock().Now());
      if (p_.duration_s > 0 && now_s >= p_.duration_s) break;
      fault = session_.fault();
      if (!fault.empty()) break;
      if (teleop_) {
        TeleopTick();
      } else {
        ControllerTick();
      }
      OdometryTick(now_s);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (live_) live_->runner().Stop();
    session_.Close();
    PrintCounters();
    if (!fault.empty()) {
      std::cerr << "sonarvision_ros: error: " << p_.robot << ": " << fault << "\n";
      return 1;
    }
    return 0;
  }

 private:
  void TeleopTick() {
    robot_.TakeRanges();  // published on the way
    if (std::optional<CameraFrame> f = robot_.TakeFrame()) {
      const LandmarkFix fix = a_.Process(*f);
      if (Publishable(fix)) node_.PublishLandmark(ToValue(fix, camera_.forward_m));
    }
    const std::optional<rosport::TwistValue> tw = node_.LatestTwist(p_.cmd_vel_timeout_s);
    if (tw) {
      robot_.Drive({tw->forward_mps, tw->turn_radps});
      stopped_by_timeout_ = false;
    } else if (!stopped_by_timeout_) {
      robot_.Drive({});  // the teleop went quiet: stop, as a base driver's watchdog does
      stopped_by_timeout_ = true;
    }
  }

  void ControllerTick() {
    const RealtimeFusion& rt = live_->runner();
    if (auto s = rt.LastStep(); s && s->sequence != seen_step_) {
      node_.PublishDecision(ToValue(s->value, s->stamp));
      seen_step_ = s->sequence;
    }
    if (auto f = rt.LastLandmark(); f && f->sequence != seen_fix_) {
      if (Publishable(f->value)) node_.PublishLandmark(ToValue(f->value, camera_.forward_m));
      seen_fix_ = f->sequence;
    }
    if (node_.LatestTwist(p_.cmd_vel_timeout_s) && ignored_twists_++ == 0)
      std::cerr << "sonarvision_ros: cmd_vel ignored: the " << p_.controller
                << " controller drives\n";
  }

  void OdometryTick(double now_s) {
    if (now_s < next_odom_s_) return;
    next_odom_s_ = std::max(next_odom_s_ + 1.0 / p_.odom_rate_hz, now_s);
    const OdometryReading o = session_.robot().Odometry();
    node_.PublishOdometry(
        {now_s, o.pose.x_m, o.pose.y_m, o.pose.heading_rad, o.forward_mps, o.turn_radps});
  }

  void PrintCounters() {
    const rosport::Counters n = node_.counters();
    node_.Close();
    auto u = [](std::uint64_t x) { return static_cast<unsigned long long>(x); };
    std::fprintf(stderr,
                 "sonarvision_ros: %.1f s: %llu ranges, %llu odometry, %llu raw and %llu JPEG "
                 "images, %llu landmarks, %llu decisions; %llu Twists (%llu bad)%s\n",
                 ToSeconds(session_.clock().Now()), u(n.ranges), u(n.odometry), u(n.images),
                 u(n.jpegs), u(n.landmarks), u(n.decisions), u(n.twists), u(n.bad_twists),
                 p_.bag.empty() ? "" : (", bag " + p_.bag).c_str());
  }

  rosport::Node& node_;
  const rosport::Parameters& p_;
  const bool teleop_;
  const std::optional<NavController> nav_;
  const CameraGeometry camera_{};  ///< a webcam where the simulator's camera sits
  RobotSession session_;
  PublishingRobot robot_;
  VisionProcessor a_;  ///< teleop: the landmark, published as seen
  std::unique_ptr<RealtimeController> live_;
  double next_odom_s_ = 0.0;
  std::uint64_t seen_step_ = 0, seen_fix_ = 0, ignored_twists_ = 0;
  bool stopped_by_timeout_ = true;
};

}  // namespace
}  // namespace sv

int main(int argc, char** argv) {
  // Our own options come out of argv; the rest (remappings, _param:=value) go to ROS.
  std::vector<char*> ros_args{argv[0]};
  double master_wait_s = 10;
  std::string profile_name;
  std::vector<std::string> settings;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::cout << sv::kHelp;
      return 0;
    }
    if (std::strcmp(argv[i], "--master-wait") == 0) {
      char* end = nullptr;
      master_wait_s = i + 1 < argc ? std::strtod(argv[i + 1], &end) : -1;
      if (end == nullptr || *end != '\0' || !(master_wait_s >= 0 && master_wait_s <= 3600)) {
        std::cerr << "sonarvision_ros: error: --master-wait: seconds in [0, 3600]\n";
        return 2;
      }
      ++i;
      continue;
    }
    if (std::strcmp(argv[i], "--profile") == 0 || std::strcmp(argv[i], "--set") == 0) {
      if (i + 1 >= argc) {
        std::cerr << "sonarvision_ros: error: " << argv[i] << ": needs a value\n";
        return 2;
      }
      (argv[i][2] == 'p' ? profile_name : settings.emplace_back()) = argv[i + 1];
      ++i;
      continue;
    }
    ros_args.push_back(argv[i]);
  }
  int ros_argc = static_cast<int>(ros_args.size());
  sv::cli::InterruptFlag();  // SIGINT/SIGTERM finish the bag instead of killing the node
  try {
    const sv::ControllerProfile profile = sv::ResolveProfile(profile_name, settings);
    std::unique_ptr<sv::rosport::Node> node =
        sv::rosport::StartNode(ros_argc, ros_args.data(), "sonarvision", master_wait_s);
    return sv::Bridge(*node, profile).Run();
  } catch (const std::exception& e) {
    std::cerr << "sonarvision_ros: error: " << e.what() << "\n";
    return 2;
  }
}
