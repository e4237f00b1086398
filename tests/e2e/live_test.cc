// The live view (--foxglove) watched by Foxglove's own WebSocket client (@foxglove/ws-protocol,
// installed by scripts/test.sh, through tests/foxglove/check_live.mjs): every channel a real-time
// run advertises is received and decoded with its schema within 2 s of subscribing.

#include <gtest/gtest.h>

#include <csignal>

#include "e2e_util.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sv::e2e::Result;
using sv::e2e::RunCli;
using sv::e2e::Shell;
using sv::e2e::Slurp;
using sv::e2e::TempDir;
using namespace std::chrono_literals;

/// The CLI in the background with --foxglove 0 (a free port); stopped by its pid.
class LiveRun {
 public:
  LiveRun(const fs::path& dir, const std::string& args) : log_(dir / "cli.log") {
    pid_ = std::stoi(Shell(std::string(SV_CLI) + " " + args + " --foxglove 0 > " + log_.string() +
                           " 2>&1 & echo $!")
                         .out);
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < end) {
      const std::string out = Slurp(log_);
      const auto at = out.find("foxglove: serving ");
      if (at != std::string::npos && out.find('\n', at) != std::string::npos) {
        url_ = out.substr(at + 18, out.find('\n', at) - at - 18);
        break;
      }
      std::this_thread::sleep_for(20ms);
    }
  }
  ~LiveRun() {
    if (pid_ > 0) ::kill(pid_, SIGKILL);
  }
  const std::string& url() const { return url_; }
  std::string log() const { return Slurp(log_); }

 private:
  fs::path log_;
  int pid_ = -1;
  std::string url_;
};

bool ClientInstalled() {
  const fs::path dir = fs::path(SV_LIVE_CHECK).parent_path();
  if (fs::exists(dir / "node_modules" / "@foxglove" / "ws-protocol") &&
      fs::exists(dir.parent_path() / "mcap" / "node_modules" / "ajv"))
    return true;
  ADD_FAILURE() << "@foxglove/ws-protocol is not installed: run scripts/test.sh (it runs npm "
                   "install in tests/foxglove and tests/mcap)";
  return false;
}

json Watch(const std::string& url, const std::string& args) {
  const Result r = Shell("node " + std::string(SV_LIVE_CHECK) + " " + url + " " + args, 60);
  EXPECT_EQ(r.code, 0) << r.out;
  const auto brace = r.out.rfind("\n{");
  return json::parse(brace == std::string::npos ? r.out : r.out.substr(brace + 1), nullptr, false);
}

TEST(LiveView, ARealtimeSimRunStreamsEveryChannelToFoxglovesClient) {
  if (!ClientInstalled()) return;
  const fs::path d = TempDir("live_sim");
  LiveRun run(d, "sim run --world builtin:door --realtime --duration 60 --out " +
                     (d / "out").string() + " --record " + (d / "frames").string());
  ASSERT_FALSE(run.url().empty()) << run.log();
  EXPECT_EQ(run.url().rfind("ws://127.0.0.1:", 0), 0u) << run.url();
  // The channels this run has messages on, as its MCAP log names them (tests/e2e/log_test.cc).
  const json j =
      Watch(run.url(),
            "--within 2 --watch 2 --expect /world,/tf_static,/robot/pose,/robot/odometry,"
            "/sonar/raw,/cmd_vel,/tf,/sonar/cones,/sonar/points,/camera/image,"
            "/camera/calibration");
  ASSERT_TRUE(j.is_object()) << run.log();
  EXPECT_EQ(j["capabilities"], json::array({"time"}));  // no teleop on sim run
  EXPECT_GT(j["times"].get<int>(), 0);
  const json& t = j["topics"];
  EXPECT_EQ(t["/world"]["schema"], "foxglove.SceneUpdate");
  EXPECT_EQ(t["/robot/pose"]["schema"], "foxglove.PoseInFrame");
  EXPECT_EQ(t["/camera/image"]["schema"], "foxglove.CompressedImage");
  EXPECT_EQ(t["/sonar/raw"]["schema"], "sv.RangeReading");
  EXPECT_EQ(t["/camera/image"]["first"]["format"], "jpeg");
  EXPECT_EQ(t["/robot/pose"]["first"]["frame_id"], "world");
  for (const auto& [topic, v] : t.items()) {
    EXPECT_GE(v["messages"].get<int>(), 1) << topic;
    EXPECT_LE(v["latency_ms"].get<int>(), 2000) << topic;
  }
  // The pose streams: at least half of its 10 Hz in the 2 s watched.
  EXPECT_GE(t["/robot/pose"]["messages"].get<int>(), 10);
}

// The ros2 profile's channels live: CDR messages decoded with their ros2msg schemas.
TEST(LiveView, TheRos2ProfileStreamsToo) {
  if (!ClientInstalled()) return;
  const fs::path d = TempDir("live_ros2");
  LiveRun run(d, "sim run --world builtin:door --realtime --duration 60 --log-profile ros2 --out " +
                     (d / "out").string());
  ASSERT_FALSE(run.url().empty()) << run.log();
  const json j = Watch(run.url(), "--within 2 --expect /tf_static,/tf,/odom,/robot/pose,/cmd_vel");
  ASSERT_TRUE(j.is_object()) << run.log();
  EXPECT_EQ(j["topics"]["/robot/pose"]["schema"], "geometry_msgs/msg/PoseStamped");
  EXPECT_EQ(j["topics"]["/robot/pose"]["encoding"], "cdr");
  EXPECT_EQ(j["topics"]["/cmd_vel"]["schema"], "geometry_msgs/msg/Twist");
}

// robot run on sim serve's simulated Pioneer, watched live; the viewer's Twist drives it.
TEST(LiveView, RobotRunStreamsAndTakesTheViewersTeleop) {
  if (!ClientInstalled()) return;
  const fs::path d = TempDir("live_robot");
  const int serve =
      std::stoi(Shell(std::string(SV_CLI) + " sim serve --port 0 --out " + (d / "srv").string() +
                      " > " + (d / "serve.log").string() + " 2>&1 & echo $!")
                    .out);
  std::string log, link;
  for (int i = 0; i < 500 && link.empty(); ++i) {
    std::this_thread::sleep_for(20ms);
    log = Slurp(d / "serve.log");
    const auto on = log.find(" on ");
    const auto end = on == std::string::npos ? on : log.find_first_of(",\n", on);
    if (end != std::string::npos) link = "tcp:" + log.substr(on + 4, end - on - 4);
  }
  ASSERT_FALSE(link.empty()) << log;
  {
    LiveRun run(d, "robot run --connect " + link + " --controller wander --duration 30 --out " +
                       (d / "robot").string() + " --foxglove-teleop");
    ASSERT_FALSE(run.url().empty()) << run.log();
    const json j = Watch(run.url(),
                         "--within 2 --teleop --expect /world,/tf_static,/robot/pose,"
                         "/robot/odometry,/sonar/raw,/cmd_vel,/tf");
    ASSERT_TRUE(j.is_object()) << run.log();
    EXPECT_EQ(j["capabilities"], json::array({"time", "clientPublish"}));
    EXPECT_EQ(j["teleop"], true);
    EXPECT_EQ(j["topics"]["/robot/pose"]["first"]["frame_id"], "odom");
  }
  ::kill(serve, SIGKILL);
}

// sim serve's first robot live, driven by a robot run client over ARCOS: its true pose, odometry,
// sonar and camera reach the viewer; the served robot moves in the stream.
TEST(LiveView, SimServeStreamsItsFirstRobot) {
  if (!ClientInstalled()) return;
  const fs::path d = TempDir("live_serve");
  LiveRun serve(d, "sim serve --port 0 --camera-port 0 --duration 60");
  ASSERT_FALSE(serve.url().empty()) << serve.log();
  // The live view's address is printed before the ARCOS endpoints: wait for those too.
  std::string log = serve.log();
  auto on = log.find(" on "), end = on == std::string::npos ? on : log.find(',', on);
  for (int i = 0; i < 500 && end == std::string::npos; ++i) {
    std::this_thread::sleep_for(20ms);
    log = serve.log();
    on = log.find(" on ");
    end = on == std::string::npos ? on : log.find(',', on);
  }
  ASSERT_NE(end, std::string::npos) << log;
  const int client = std::stoi(
      Shell(std::string(SV_CLI) + " robot run --connect tcp:" + log.substr(on + 4, end - on - 4) +
            " --controller wander --duration 30 --out " + (d / "robot").string() + " > " +
            (d / "robot.log").string() + " 2>&1 & echo $!")
          .out);
  for (int i = 0; i < 500 && Slurp(d / "robot.log").find("connected to") == std::string::npos; ++i)
    std::this_thread::sleep_for(20ms);
  std::this_thread::sleep_for(500ms);  // the client drives
  const json j = Watch(serve.url(),
                       "--within 2 --watch 2 --expect /world,/tf_static,/robot/pose,"
                       "/robot/odometry,/sonar/raw,/tf,/camera/image,/camera/calibration");
  ::kill(client, SIGKILL);
  ASSERT_TRUE(j.is_object()) << serve.log();
  EXPECT_EQ(j["capabilities"], json::array({"time"}));
  const json& t = j["topics"];
  EXPECT_EQ(t["/robot/pose"]["first"]["frame_id"], "world");
  EXPECT_EQ(t["/camera/image"]["first"]["format"], "jpeg");
  EXPECT_GE(t["/robot/pose"]["messages"].get<int>(), 10);
  for (const auto& [topic, v] : t.items()) EXPECT_LE(v["latency_ms"].get<int>(), 2000) << topic;
  // Standing still the robot has zero odometry; the client's wander has moved it.
  const json& o = t["/robot/odometry"]["first"];
  EXPECT_GT(std::abs(o["x_m"].get<double>()) + std::abs(o["y_m"].get<double>()) +
                std::abs(o["forward_mps"].get<double>()) + std::abs(o["turn_radps"].get<double>()),
            0.0)
      << o.dump() << Slurp(d / "robot.log");
}

// sim serve --foxglove-teleop: the viewer's Twist drives robot 0 (tests/foxglove/teleop_serve.mjs),
// within the robot's limits; garbage gets an error status; the robot stops once the viewer's
// command has timed out.
TEST(LiveView, SimServeTakesTheViewersTeleop) {
  if (!ClientInstalled()) return;
  const fs::path d = TempDir("live_serve_teleop");
  LiveRun serve(d, "sim serve --port 0 --duration 60 --foxglove-teleop");
  ASSERT_FALSE(serve.url().empty()) << serve.log();
  const Result r = Shell("node " + std::string(SV_TELEOP_SERVE) + " " + serve.url(), 60);
  ASSERT_EQ(r.code, 0) << r.out << serve.log();
  const json j = json::parse(r.out.substr(r.out.rfind("\n{") + 1), nullptr, false);
  ASSERT_TRUE(j.is_object()) << r.out;
  EXPECT_EQ(j["capabilities"], json::array({"time", "clientPublish"}));
  const auto moved = [](const json& a, const json& b) {
    return std::hypot(b["x"].get<double>() - a["x"].get<double>(),
                      b["y"].get<double>() - a["y"].get<double>());
  };
  // 1.5 s of 0.3 m/s and 0.5 rad/s (from rest, at the robot's accelerations): forward and left.
  EXPECT_GT(moved(j["before"], j["driven"]), 0.15) << j.dump();
  EXPECT_GT(j["driven"]["yaw"].get<double>() - j["before"]["yaw"].get<double>(), 0.2) << j.dump();
  ASSERT_FALSE(j["plain_commands"].empty()) << j.dump();
  EXPECT_EQ(j["plain_commands"][0], (json{{"forward_mps", 0.3}, {"turn_radps", 0.5}}));
  // A Twist of 1e300 drives at the robot's limits (0.6 m/s, 0.75 rad/s), never beyond.
  EXPECT_EQ(j["huge_commands"].back(), (json{{"forward_mps", 0.6}, {"turn_radps", -0.75}}));
  for (const json& c : j["huge_commands"]) EXPECT_LE(c["forward_mps"].get<double>(), 0.6);
  ASSERT_FALSE(j["garbage_errors"].empty()) << j.dump();
  EXPECT_EQ(j["garbage_errors"][0], "twist: \"linear.x\" is not a finite number");
  EXPECT_EQ(moved(j["stopped"], j["later"]), 0.0) << j.dump();  // the viewer gone: it stands
  EXPECT_EQ(j["stopped"]["yaw"], j["later"]["yaw"]) << j.dump();
  const std::string log = serve.log();
  EXPECT_NE(log.find("robot r0: the viewer's teleop drives it"), std::string::npos) << log;
  EXPECT_NE(log.find("robot r0: the viewer's teleop timed out"), std::string::npos) << log;
}

// nav soak's real-time run live: the processors' outputs stream beside the robot's.
TEST(LiveView, NavSoakStreamsTheProcessors) {
  if (!ClientInstalled()) return;
  const fs::path d = TempDir("live_soak");
  LiveRun run(d, "nav soak --world builtin:door --duration 600 --time-scale 10");
  ASSERT_FALSE(run.url().empty()) << run.log();
  const json j = Watch(run.url(),
                       "--within 2 --expect /world,/tf_static,/robot/pose,/robot/odometry,"
                       "/sonar/raw,/sonar/filtered,/fusion,/cmd_vel,/tf,/camera/image");
  ASSERT_TRUE(j.is_object()) << run.log();
  EXPECT_EQ(j["topics"]["/fusion"]["schema"], "sv.FusionStep");
  EXPECT_EQ(j["topics"]["/robot/pose"]["first"]["frame_id"], "world");
}

TEST(LiveView, TheLiveViewLeavesAVirtualTimeRunsResultsAsTheyAre) {
  const fs::path d = TempDir("live_nav");
  const Result plain = RunCli("nav run --world builtin:door --json --out " + (d / "a").string());
  ASSERT_EQ(plain.code, 0) << plain.out;
  const Result live =
      RunCli("nav run --world builtin:door --json --foxglove 0 --out " + (d / "b").string());
  ASSERT_EQ(live.code, 0) << live.out;
  EXPECT_NE(live.out.find("foxglove: serving ws://127.0.0.1:"), std::string::npos) << live.out;
  const json a = json::parse(Slurp(d / "a" / "run.json"));
  ASSERT_TRUE(a.contains("path_length_m")) << a.dump();
  EXPECT_EQ(a, json::parse(Slurp(d / "b" / "run.json")));  // every figure, bit for bit
}

TEST(LiveView, BadAddressesAreOneLineErrors) {
  Result r = RunCli("sim run --world builtin:door --duration 1 --foxglove 70000");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--foxglove: port 70000 is over 65535"), std::string::npos) << r.out;
  r = RunCli("nav run --world builtin:door --foxglove nowhere:80");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--foxglove: 'nowhere' is not an IP address"), std::string::npos) << r.out;
  r = RunCli("sim serve --port 0 --duration 1 --foxglove 70000");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out, "sonarvision: error: --foxglove: port 70000 is over 65535\n");
  r = RunCli("sim serve --port 0 --duration 1 --foxglove-teleop");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out, "sonarvision: error: --foxglove-teleop: needs --foxglove [HOST:]PORT\n");
  r = RunCli("nav soak --duration 1 --foxglove nowhere:80");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--foxglove: 'nowhere' is not an IP address"), std::string::npos) << r.out;
}

}  // namespace
