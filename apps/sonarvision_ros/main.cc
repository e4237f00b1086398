// sonarvision_ros: a ROS 1 node that runs a simulated or real robot through sonarvision and
// speaks standard messages (the topics are listed in src/sonarvision/ros/ros_port.h and
// `sonarvision_ros --help`). In teleop mode a Twist on cmd_vel drives the robot; with
// `_controller:=fusion` the paper's controller (processors A, B and C) drives and publishes
// what it decided.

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
#include "sonarvision/fusion/profile.h"
#include "sonarvision/fusion/realtime.h"
#include "sonarvision/nav/nav_eval.h"
#include "sonarvision/nav/sim_robot.h"
#include "sonarvision/ros/ros_port.h"
#include "sonarvision/sim/world_io.h"

namespace sv {
namespace {

constexpr const char* kHelp =
    R"(sonarvision_ros: a ROS 1 node for a simulated or real Pioneer with a camera

Usage: sonarvision_ros [_param:=value ...] [ROS remappings]
  (needs a master: ROS_MASTER_URI, e.g. `rosmaster --core -p 11311 &`)

Parameters (private, ~name):
  _robot:=sim:WORLD          an in-process simulated robot in WORLD (default sim:builtin:door;
                             any `sonarvision sim world` spec or a world file)
  _robot:=tcp:HOST:PORT      a Pioneer over ARCOS: MobileSim, `sonarvision sim serve`, a robot
  _robot:=serial:/dev/ttyS0[@BAUD]   a Pioneer on a serial line
  _controller:=teleop        cmd_vel drives (default); or fusion, sonar-only, vision-only,
                             teacher: the controller drives and publishes its decisions
  _model:=FILE               the MLP of fusion/sonar-only/vision-only (default data/models)
  _camera:=SRC               a real robot's camera: v4l2:/dev/video0, mjpeg:HOST:PORT, file:F
  _time_scale:=1.0           simulated robot: robot seconds per wall second
  _duration:=0               stop after this many robot seconds (0: until SIGINT)
  _odom_rate:=20             odometry, tf, truth and clock rate (Hz)
  _cmd_vel_timeout:=0.5      teleop: stop when no Twist came for this long (s)
  _bag:=FILE.bag             record what is published (JPEG images, not raw ones)
  _seed:=1  _host_baud:=-1  _jpeg_quality:=90
Options: --master-wait S (how long to wait for the master, default 10 s),
  --profile NAME|FILE (the controller profile: default, paper or a YAML file),
  --set KEY=VALUE (one profile key, repeatable), --help

Publishes: sonar/range_0..7 (sensor_msgs/Range, frames sonar_0..7: +90, +50, +30, +10, -10,
  -30, -50, -90 deg), odom (nav_msgs/Odometry), tf (odom->base_link), tf_static (base_link->
  sonar_K, camera), camera/image_raw (sensor_msgs/Image bgr8), camera/image_raw/compressed
  (sensor_msgs/CompressedImage), landmark (geometry_msgs/PointStamped), landmark/image
  (std_msgs/Float32MultiArray), fusion/cmd_vel (geometry_msgs/Twist), fusion/inputs
  (std_msgs/Float32MultiArray: the 36 MLP inputs, the turn, the command), and for simulated
  robots truth/pose (geometry_msgs/PoseStamped, map) and clock (rosgraph_msgs/Clock).
Subscribes: cmd_vel (geometry_msgs/Twist; NaN or infinite fields are ignored).
)";

// The robot the node runs: a simulated one in process, or a Pioneer over a link.
class RobotSession {
 public:
  explicit RobotSession(const rosport::Parameters& p) {
    if (p.robot.rfind("sim:", 0) == 0) {
      SimulatedRobotConfig c;
      c.run.seed = static_cast<std::uint64_t>(p.seed);
      c.time_scale = p.time_scale;
      sim_ = std::make_unique<SimulatedRobot>(LoadWorld(p.robot.substr(4)), c);
      sim_->Start();
      return;
    }
    std::unique_ptr<ByteStream> link;
    try {
      link = OpenLink(p.robot);
    } catch (const IoError& e) {
      throw InputError("~robot: " + p.robot + ": " + e.what());
    }
    events_ = std::make_unique<MemoryEventLog>();
    PioneerConfig pc;
    pc.host_baud = p.host_baud;
    pioneer_ = std::make_unique<PioneerDriver>(std::move(link), wall_, pc, events_.get());
    std::cerr << "sonarvision_ros: connected to " << pioneer_->identity().name << " ("
              << pioneer_->identity().subclass << ") on " << p.robot << "\n";
    if (!p.camera.empty()) camera_ = OpenCameraSource(p.camera, wall_);
    frames_ = std::make_unique<CameraWithOdometry>(camera_.get(), *pioneer_);
  }

  RobotInterface& robot() { return sim_ ? static_cast<RobotInterface&>(*sim_) : *pioneer_; }
  FrameSource& frames() { return sim_ ? static_cast<FrameSource&>(*sim_) : *frames_; }
  const Clock& clock() const { return sim_ ? sim_->clock() : wall_; }
  /// The simulated camera's, or the default one for a real robot's webcam.
  const CameraConfig& camera_config() const {
    return sim_ ? sim_->camera_config() : default_camera_;
  }
  SimulatedRobot* sim() { return sim_.get(); }
  std::string fault() const { return pioneer_ ? pioneer_->fault() : ""; }
  void Close() {
    robot().Drive({});
    if (sim_) sim_->Stop();
    if (pioneer_) pioneer_->Close();
  }

 private:
  WallClock wall_;
  CameraConfig default_camera_;
  std::unique_ptr<SimulatedRobot> sim_;
  std::unique_ptr<MemoryEventLog> events_;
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

int RunBridge(rosport::Node& node, const ControllerProfile& profile) {
  const rosport::Parameters& p = node.parameters();
  const bool teleop = p.controller == "teleop";
  std::optional<NavController> nav;
  if (!teleop) nav = MakeNavController(p.controller, p.model, profile);  // names a bad one
  RobotSession session(p);
  PublishingRobot robot(session, node);
  const CameraConfig& cam = session.camera_config();
  node.SetMounts(SonarMounts(robot.Transducers()),
                 {"camera", cam.forward_m, 0.0, cam.height_m, 0.0, -cam.pitch.radians()});

  NavRunConfig defaults;
  ApplyProfile(profile, teleop ? "fusion" : p.controller, &defaults);
  VisionProcessor a(NavVisionConfig(defaults));
  SonarProcessor b(defaults.sonar);
  std::unique_ptr<SteeringPolicy> policy;
  std::unique_ptr<FusionProcessor> c;
  std::unique_ptr<RealtimeFusion> rt;
  if (!teleop) {
    policy = nav->make();
    c = std::make_unique<FusionProcessor>(defaults.fusion, policy.get());
    RealtimeConfig rc;
    rc.b_period = FromSeconds(defaults.timing.b_period_s);
    rc.c_period = FromSeconds(defaults.timing.c_period_s);
    rc.time_scale = session.sim() ? p.time_scale : 1.0;
    rt = std::make_unique<RealtimeFusion>(session.clock(), robot, robot, robot, a, b, *c, rc);
    rt->Start();
  }
  std::cerr << "sonarvision_ros: " << p.robot << ", controller " << p.controller
            << (p.bag.empty() ? "" : ", recording " + p.bag) << "\n";

  const std::atomic<bool>& interrupted = cli::InterruptFlag();
  const Clock& clock = session.clock();
  const double odom_period_s = 1.0 / p.odom_rate_hz;
  double next_odom_s = 0.0;
  std::uint64_t seen_step = 0, seen_fix = 0, ignored_twists = 0;
  bool stopped_by_timeout = true;
  std::string fault;
  while (node.ok() && !interrupted) {
    const double now_s = ToSeconds(clock.Now());
    if (p.duration_s > 0 && now_s >= p.duration_s) break;
    fault = session.fault();
    if (!fault.empty()) break;
    if (teleop) {
      robot.TakeRanges();  // published on the way
      if (std::optional<CameraFrame> f = robot.TakeFrame()) {
        const LandmarkFix fix = a.Process(*f);
        if (Publishable(fix)) node.PublishLandmark(ToValue(fix, cam.forward_m));
      }
      const std::optional<rosport::TwistValue> tw = node.LatestTwist(p.cmd_vel_timeout_s);
      if (tw) {
        robot.Drive({tw->forward_mps, tw->turn_radps});
        stopped_by_timeout = false;
      } else if (!stopped_by_timeout) {
        robot.Drive({});  // the teleop went quiet: stop, as a base driver's watchdog does
        stopped_by_timeout = true;
      }
    } else {
      if (auto s = rt->LastStep(); s && s->sequence != seen_step) {
        node.PublishDecision(ToValue(s->value, s->stamp));
        seen_step = s->sequence;
      }
      if (auto f = rt->LastLandmark(); f && f->sequence != seen_fix) {
        if (Publishable(f->value)) node.PublishLandmark(ToValue(f->value, cam.forward_m));
        seen_fix = f->sequence;
      }
      if (node.LatestTwist(p.cmd_vel_timeout_s) && ignored_twists++ == 0)
        std::cerr << "sonarvision_ros: cmd_vel ignored: the " << p.controller
                  << " controller drives\n";
    }
    if (now_s >= next_odom_s) {
      next_odom_s = std::max(next_odom_s + odom_period_s, now_s);
      const OdometryReading o = session.robot().Odometry();
      node.PublishOdometry(
          {now_s, o.pose.x_m, o.pose.y_m, o.pose.heading_rad, o.forward_mps, o.turn_radps});
      if (SimulatedRobot* sim = session.sim()) {
        const RobotTruth t = sim->truth();
        node.PublishTruth({now_s, t.pose.x_m, t.pose.y_m, t.pose.heading_rad});
        node.PublishClock(now_s);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (rt) rt->Stop();
  session.Close();
  const rosport::Counters n = node.counters();
  node.Close();
  std::fprintf(
      stderr,
      "sonarvision_ros: %.1f s: %llu ranges, %llu odometry, %llu raw and %llu JPEG "
      "images, %llu landmarks, %llu decisions; %llu Twists (%llu bad)%s\n",
      ToSeconds(clock.Now()), static_cast<unsigned long long>(n.ranges),
      static_cast<unsigned long long>(n.odometry), static_cast<unsigned long long>(n.images),
      static_cast<unsigned long long>(n.jpegs), static_cast<unsigned long long>(n.landmarks),
      static_cast<unsigned long long>(n.decisions), static_cast<unsigned long long>(n.twists),
      static_cast<unsigned long long>(n.bad_twists),
      p.bag.empty() ? "" : (", bag " + p.bag).c_str());
  if (!fault.empty()) {
    std::cerr << "sonarvision_ros: error: " << p.robot << ": " << fault << "\n";
    return 1;
  }
  return 0;
}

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
    return sv::RunBridge(*node, profile);
  } catch (const std::exception& e) {
    std::cerr << "sonarvision_ros: error: " << e.what() << "\n";
    return 2;
  }
}
