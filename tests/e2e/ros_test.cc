// The ROS 1 node on loopback: a master on a free port, `sonarvision sim serve` as the Pioneer,
// `sonarvision_ros` connected to it over ARCOS, and the ROS tools (rostopic, rosbag) checking
// what it publishes, that a Twist moves it, that the fusion controller drives with a
// parameter, and that its bag reads back; the server's summary gives the truth.

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <csignal>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "e2e_util.h"

namespace {

namespace fs = std::filesystem;
using sv::e2e::Result;
using sv::e2e::Shell;
using sv::e2e::Slurp;
using sv::e2e::TempDir;
using namespace std::chrono_literals;

int FreePort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t n = sizeof a;
  if (s < 0 || ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &n) != 0) {
    if (s >= 0) ::close(s);
    return -1;
  }
  const int port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

// A master and the environment every ROS command of a test runs in; the node in the background.
class RosGraph {
 public:
  explicit RosGraph(const std::string& name) : dir_(TempDir("ros_" + name)) {
    const int port = FreePort();
    env_ = "ROS_MASTER_URI=http://127.0.0.1:" + std::to_string(port) +
           " ROS_IP=127.0.0.1 ROS_HOME=" + (dir_ / "home").string() + " ";
    master_pid_ = Background("rosmaster --core -p " + std::to_string(port), "master.log");
    // The master is up when rostopic can list the graph.
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < end && Ros("rostopic list", 5).code != 0)
      std::this_thread::sleep_for(200ms);
  }
  ~RosGraph() {
    if (node_pid_ > 0) ::kill(node_pid_, SIGKILL);
    if (sim_pid_ > 0) ::kill(sim_pid_, SIGKILL);
    if (master_pid_ > 0) ::kill(master_pid_, SIGKILL);
  }

  // `sim serve` on builtin:door with its camera; the node's parameters that reach them.
  std::string StartSim() {
    const std::string cmd = std::string(SV_CLI) + " sim serve --world builtin:door --port 0 " +
                            "--camera-port 0 --out " + (dir_ / "srv").string();
    sim_pid_ = Background(cmd, "sim.log");
    const std::regex where(R"(on (127\.0\.0\.1:[0-9]+), camera (mjpeg:127\.0\.0\.1:[0-9]+))");
    std::smatch m;
    const auto end = std::chrono::steady_clock::now() + 20s;
    std::string log;
    while (std::chrono::steady_clock::now() < end) {
      log = Slurp(dir_ / "sim.log");
      if (std::regex_search(log, m, where))
        return "_robot:=tcp:" + m.str(1) + " _camera:=" + m.str(2);
      std::this_thread::sleep_for(50ms);
    }
    ADD_FAILURE() << "sim serve did not start: " << log;
    return "";
  }
  // Interrupts the server; its summary (the robot's true path).
  nlohmann::json StopSim() {
    ::kill(sim_pid_, SIGINT);
    const fs::path summary = dir_ / "srv" / "summary.json";
    const auto end = std::chrono::steady_clock::now() + 30s;
    while (!fs::exists(summary) && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(50ms);
    sim_pid_ = -1;
    return fs::exists(summary) ? nlohmann::json::parse(Slurp(summary)) : nlohmann::json{};
  }
  const fs::path& dir() const { return dir_; }

  Result Ros(const std::string& cmd, int limit_s) const { return Shell(env_ + cmd, limit_s); }

  void StartNode(const std::string& params) {
    node_pid_ = Background(std::string(SV_ROS_NODE) + " " + params, "node.log");
  }
  // Waits until `topic` has published (the node is up), true if it did.
  bool WaitFor(const std::string& topic) const {
    const auto end = std::chrono::steady_clock::now() + 30s;
    while (std::chrono::steady_clock::now() < end) {
      if (Ros("rostopic echo -n 1 --noarr " + topic, 10).code == 0) return true;
      std::this_thread::sleep_for(200ms);
    }
    return false;
  }
  // SIGINT, then waits for the node to finish; returns its log.
  std::string StopNode() {
    ::kill(node_pid_, SIGINT);
    const auto end = std::chrono::steady_clock::now() + 30s;
    while (::kill(node_pid_, 0) == 0 && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(50ms);
    node_pid_ = -1;
    return Slurp(dir_ / "node.log");
  }
  // Waits for the node to exit by itself (a duration); returns its log.
  std::string WaitNode(std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (::kill(node_pid_, 0) == 0 && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(100ms);
    return Slurp(dir_ / "node.log");
  }

 private:
  int Background(const std::string& cmd, const std::string& log) {
    const std::string line = env_ + "exec " + cmd + " > " + (dir_ / log).string() + " 2>&1";
    return std::stoi(Shell("sh -c '" + sv::e2e::Quote(line) + "' & echo $!").out);
  }
  fs::path dir_;
  std::string env_;
  int master_pid_ = -1, node_pid_ = -1, sim_pid_ = -1;
};

// The rates `rostopic hz` measured, by topic (its last table).
std::map<std::string, double> Rates(const std::string& out) {
  std::map<std::string, double> r;
  const std::regex row(R"((/\S+)\s+([0-9.]+)\s+[0-9.]+\s+[0-9.]+\s+[0-9.]+\s+[0-9]+)");
  std::istringstream in(out);
  std::string line;
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_search(line, m, row)) r[m[1]] = std::stod(m[2]);
  return r;
}

double OdomX(const RosGraph& g) {
  const Result r = g.Ros("rostopic echo -n 1 /odom/pose/pose/position/x", 15);
  return r.code == 0 ? std::stod(r.out) : -1e9;
}

std::map<std::string, int> BagTopics(const RosGraph& g, const fs::path& bag) {
  const Result r = g.Ros("rosbag info --yaml " + bag.string(), 60);
  std::map<std::string, int> t;
  if (r.code != 0) return t;
  const YAML::Node y = YAML::Load(r.out);
  for (const YAML::Node& n : y["topics"]) t[n["topic"].as<std::string>()] = n["messages"].as<int>();
  return t;
}

// The count the node's summary line gives for `what` ("123 ranges").
int Summary(const std::string& log, const std::string& what) {
  std::smatch m;
  const std::regex re("([0-9]+) " + what);
  return std::regex_search(log, m, re) ? std::stoi(m[1]) : -1;
}

TEST(RosNode, PublishesAtItsRatesATwistMovesItAndTheBagReadsBack) {
  RosGraph g("teleop");
  const fs::path bag = g.dir() / "run.bag";
  g.StartNode(g.StartSim() + " _bag:=" + bag.string());
  ASSERT_TRUE(g.WaitFor("/odom")) << Slurp(g.dir() / "node.log");

  const Result topics = g.Ros("rostopic list", 15);
  for (const char* t :
       {"/sonar/range_0", "/sonar/range_7", "/odom", "/tf", "/tf_static", "/camera/image_raw",
        "/camera/image_raw/compressed", "/landmark", "/cmd_vel"})
    EXPECT_NE(topics.out.find(std::string(t) + "\n"), std::string::npos) << t << topics.out;
  const Result info = g.Ros("rostopic info /sonar/range_3", 15);
  EXPECT_NE(info.out.find("sensor_msgs/Range"), std::string::npos) << info.out;
  const Result range = g.Ros("rostopic echo -n 1 /sonar/range_3", 15);
  EXPECT_NE(range.out.find("frame_id: \"sonar_3\""), std::string::npos) << range.out;
  EXPECT_NE(range.out.find("radiation_type: 0"), std::string::npos) << range.out;

  // Rates: odometry at ~odom_rate (20 Hz), each sonar every 8 x 40 ms (3.125 Hz), the camera
  // at 15 Hz (raw and compressed, both subscribed here).
  const Result hz = g.Ros(
      "timeout -s INT -k 3 7 rostopic hz -w 40 /odom /sonar/range_0 "
      "/camera/image_raw /camera/image_raw/compressed",
      20);
  const std::map<std::string, double> rates = Rates(hz.out);
  ASSERT_EQ(rates.size(), 4u) << hz.out;
  EXPECT_NEAR(rates.at("/odom"), 20.0, 2.0) << hz.out;
  EXPECT_NEAR(rates.at("/sonar/range_0"), 3.125, 0.4) << hz.out;
  EXPECT_NEAR(rates.at("/camera/image_raw"), 15.0, 2.0) << hz.out;
  EXPECT_NEAR(rates.at("/camera/image_raw/compressed"), 15.0, 2.0) << hz.out;

  // A Twist at 10 Hz for 4 s drives the robot forward (the server's truth agrees below).
  const double x0 = OdomX(g);
  g.Ros(
      "timeout -s INT 4 rostopic pub -r 10 /cmd_vel geometry_msgs/Twist "
      "'{linear: {x: 0.3}}'",
      15);
  // A hostile Twist is counted and ignored.
  g.Ros("rostopic pub -1 /cmd_vel geometry_msgs/Twist '{linear: {x: .nan}}'", 15);
  const double x1 = OdomX(g);
  EXPECT_GT(x1 - x0, 0.6) << x0 << " -> " << x1;
  // The teleop went quiet: the watchdog stopped the robot.
  std::this_thread::sleep_for(1s);
  const double x2 = OdomX(g);
  std::this_thread::sleep_for(1s);
  EXPECT_NEAR(OdomX(g), x2, 0.02);

  const std::string log = g.StopNode();
  EXPECT_NE(log.find("(1 bad)"), std::string::npos) << log;
  ASSERT_TRUE(fs::exists(bag)) << log;
  EXPECT_FALSE(fs::exists(bag.string() + ".part"));
  const std::map<std::string, int> in_bag = BagTopics(g, bag);
  ASSERT_FALSE(in_bag.empty()) << log;
  int ranges = 0;
  for (int k = 0; k < 8; ++k)
    ranges += in_bag.count("/sonar/range_" + std::to_string(k))
                  ? in_bag.at("/sonar/range_" + std::to_string(k))
                  : 0;
  EXPECT_EQ(ranges, Summary(log, "ranges")) << log;  // every published reading is in the bag
  EXPECT_EQ(in_bag.at("/odom"), Summary(log, "odometry")) << log;
  EXPECT_EQ(in_bag.at("/camera/image_raw/compressed"), Summary(log, "JPEG")) << log;
  EXPECT_EQ(in_bag.at("/tf_static"), 1);
  const nlohmann::json truth = g.StopSim();
  ASSERT_TRUE(truth.contains("robots")) << Slurp(g.dir() / "sim.log");
  EXPECT_GT(truth["robots"][0]["distance_m"].get<double>(), 0.6) << truth.dump();
  EXPECT_EQ(truth["robots"][0]["collisions"].get<int>(), 0) << truth.dump();
}

TEST(RosNode, TheFusionControllerDrivesAndSaysWhatItDecided) {
  RosGraph g("fusion");
  g.StartNode(g.StartSim() + " _controller:=fusion _duration:=30");
  ASSERT_TRUE(g.WaitFor("/fusion/cmd_vel")) << Slurp(g.dir() / "node.log");
  const double x0 = OdomX(g);
  const Result inputs = g.Ros("rostopic echo -n 1 /fusion/inputs", 15);
  EXPECT_NE(inputs.out.find("inputs[36]"), std::string::npos) << inputs.out;
  const Result hz =
      g.Ros("timeout -s INT -k 3 4 rostopic hz -w 20 /fusion/cmd_vel /fusion/inputs", 15);
  const std::map<std::string, double> rates = Rates(hz.out);
  ASSERT_EQ(rates.count("/fusion/cmd_vel"), 1u) << hz.out;
  // C runs every 100 ms.
  EXPECT_NEAR(rates.at("/fusion/inputs"), 10.0, 2.0) << hz.out;
  EXPECT_NEAR(rates.at("/fusion/cmd_vel"), 10.0, 2.0) << hz.out;
  // The landmark is seen on the way to the door.
  const Result lm = g.Ros("rostopic echo -n 1 /landmark", 20);
  EXPECT_NE(lm.out.find("frame_id: \"base_link\""), std::string::npos) << lm.out;
  // A Twist does not take over from the controller.
  g.Ros("timeout -s INT 2 rostopic pub -r 10 /cmd_vel geometry_msgs/Twist '{linear: {x: -0.3}}'",
        15);
  const double x1 = OdomX(g);
  EXPECT_GT(x1 - x0, 1.0) << x0 << " -> " << x1;
  const std::string log = g.WaitNode(60s);
  EXPECT_NE(log.find("cmd_vel ignored"), std::string::npos) << log;
  EXPECT_GT(Summary(log, "decisions"), 200) << log;  // 30 s of C at 10 Hz
  EXPECT_GT(Summary(log, "landmarks"), 10) << log;
  const nlohmann::json truth = g.StopSim();
  ASSERT_TRUE(truth.contains("robots")) << Slurp(g.dir() / "sim.log");
  EXPECT_EQ(truth["robots"][0]["collisions"].get<int>(), 0) << truth.dump();
}

TEST(RosNode, BadSetupsAreOneLineErrors) {
  RosGraph g("bad");
  // Private parameters stay on the master after a node exits: each case has its own name.
  int run = 0;
  auto node_named = [&] {
    return std::string(SV_ROS_NODE) + " --master-wait 2 __name:=bad" + std::to_string(++run) + " ";
  };
  std::string node = node_named();
  Result r = g.Ros(node + "_odom_rate:=fast", 30);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("~odom_rate: expected a rate in Hz"), std::string::npos) << r.out;
  node = node_named();
  r = g.Ros(node + "_controller:=autopilot", 30);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("autopilot"), std::string::npos) << r.out;
  // The controller's profile, as on the CLI: a bad key is named before anything starts.
  node = node_named();
  r = g.Ros(node + "_controller:=fusion --set safety.door_gard_m=0.4", 30);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--set safety.door_gard_m: unknown key (did you mean door_guard_m?)"),
            std::string::npos)
      << r.out;
  node = node_named();
  r = g.Ros(node + "_controller:=fusion --profile nowhere", 30);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--profile: 'nowhere'"), std::string::npos) << r.out;
  node = node_named();
  r = g.Ros(node + "_robot:=sim:builtin:door", 30);  // no simulator in the node
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("sim:builtin:door"), std::string::npos) << r.out;
  node = node_named();
  r = g.Ros(node + "_robot:=tcp:127.0.0.1:1", 30);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("~robot: tcp:127.0.0.1:1"), std::string::npos) << r.out;
  node = node_named();
  r = g.Ros(node + "_bag:=/nonexistent/dir/run.bag", 30);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("~bag: /nonexistent/dir/run.bag"), std::string::npos) << r.out;
  // No master at all: said in a line, after the wait.
  r = Shell("ROS_MASTER_URI=http://127.0.0.1:1 " + node, 30);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no ROS master at http://127.0.0.1:1"), std::string::npos) << r.out;
  r = Shell("env -u ROS_MASTER_URI " + node, 30);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("ROS_MASTER_URI is not set"), std::string::npos) << r.out;
  r = Shell(std::string(SV_ROS_NODE) + " --help", 30);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("_controller:=teleop"), std::string::npos) << r.out;
}

}  // namespace
