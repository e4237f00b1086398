// `robot run` against `sim serve`: the Pioneer driver, the fusion controller and the camera
// stream over real links (TCP, and a pseudo-terminal as a serial port) in the corridor-with-door
// world, checked for what holds on every run; the door-passing outcome in virtual time.

#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "e2e_util.h"

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
using sv::e2e::Result;
using sv::e2e::RunCli;
using sv::e2e::Shell;
using sv::e2e::Slurp;
using sv::e2e::TempDir;
using namespace std::chrono_literals;

// `sim serve` in the background; its first line says where the robot and its camera are.
class Server {
 public:
  Server(const fs::path& dir, const std::string& args) : dir_(dir) {
    const std::string cmd = std::string(SV_CLI) + " sim serve --port 0 --camera-port 0 --out " +
                            (dir / "srv").string() + " " + args + " > " +
                            (dir / "serve.log").string() + " 2>&1 & echo $!";
    pid_ = std::stoi(Shell(cmd).out);
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < end) {
      log_ = Slurp(dir / "serve.log");
      if (log_.find("camera mjpeg:") != std::string::npos) break;
      std::this_thread::sleep_for(20ms);
    }
  }
  ~Server() {
    if (pid_ > 0) ::kill(pid_, SIGKILL);
  }
  // "tcp:127.0.0.1:PORT" or "serial:/dev/pts/N"
  std::string Link() const {
    const auto serial = log_.find("serial ");
    if (serial != std::string::npos) {
      const auto end = log_.find(',', serial);
      return "serial:" + log_.substr(serial + 7, end - serial - 7);
    }
    const auto on = log_.find(" on ");
    const auto end = log_.find(',', on);
    return "tcp:" + log_.substr(on + 4, end - on - 4);
  }
  std::string Camera() const {
    const auto c = log_.find("mjpeg:");
    return log_.substr(c, log_.find('\n', c) - c);
  }
  // Interrupts the server and reads the truth it writes on the way out.
  nlohmann::json Finish() {
    ::kill(pid_, SIGINT);
    const fs::path summary = dir_ / "srv" / "summary.json";
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (!fs::exists(summary) && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(50ms);
    pid_ = -1;
    return nlohmann::json::parse(Slurp(summary));
  }
  void Kill() {
    ::kill(pid_, SIGKILL);
    pid_ = -1;
  }
  // SIGSTOP: the server stalls, its connections open but silent; SIGCONT resumes it.
  void Signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  const std::string& log() const { return log_; }

 private:
  fs::path dir_;
  int pid_ = -1;
  std::string log_;
};

// What must hold on every real-time run, however loaded the machine: the link comes up and
// syncs, SIPs arrive at the robot's 10 Hz (within bounds), the commands move the simulated robot
// as far as the odometry says, nothing touches a wall, and the session closes cleanly. Where the
// robot gets to in a wall-clock run depends on thread timing, so the door is checked in virtual
// time (RobotRun.TheFusionControllerPassesTheDoorInVirtualTime), where the run is exact.
constexpr double kRunS = 12.0;

void CheckLink(const nlohmann::json& run) {
  EXPECT_EQ(run["robot"]["name"], "sonarvision");
  EXPECT_TRUE(run["robot"]["config_packet"].get<bool>());
  EXPECT_EQ(run["ended"], "duration");
  EXPECT_EQ(run["fault"], "");
  const double d = run["duration_s"].get<double>();
  EXPECT_GE(d, kRunS);
  EXPECT_LT(d, kRunS + 3.0);
  const int sips = run["link"]["sips"].get<int>();
  EXPECT_GE(sips, static_cast<int>(8.0 * d)) << "SIPs come at 10 Hz";
  EXPECT_LE(sips, static_cast<int>(11.0 * d) + 2);
  EXPECT_LT(run["link"]["max_sip_gap_s"].get<double>(), 0.5);
  EXPECT_EQ(run["link"]["bad_checksums"].get<int>(), 0);
  EXPECT_EQ(run["link"]["bad_sips"].get<int>(), 0);
  EXPECT_GT(run["link"]["commands_sent"].get<int>(), static_cast<int>(5.0 * d));
  EXPECT_EQ(run["camera"]["error"], "");
  EXPECT_GT(run["controller_stats"]["a_frames"].get<int>(), static_cast<int>(5.0 * d));
  EXPECT_GT(run["controller_stats"]["c_cycles"].get<int>(), static_cast<int>(5.0 * d));
}

void CheckTruth(const nlohmann::json& run, const nlohmann::json& truth) {
  const nlohmann::json& robot = truth["robots"][0];
  EXPECT_EQ(robot["collisions"].get<int>(), 0) << truth.dump(2);
  EXPECT_EQ(truth["sessions"].get<int>(), 1);
  EXPECT_EQ(truth["bad_packets"].get<int>(), 0);
  EXPECT_EQ(truth["dropped_clients"].get<int>(), 0);
  EXPECT_GE(truth["commands"].get<int>(), run["link"]["commands_sent"].get<int>());
  EXPECT_EQ(truth["sips_sent"].get<int>(), run["link"]["sips"].get<int>());
  // The commands were applied: the simulated robot drove as far as the odometry says.
  const double driven = robot["distance_m"].get<double>();
  EXPECT_GT(driven, 1.0);
  EXPECT_NEAR(driven, run["odometry_path_m"].get<double>(), 0.3) << truth.dump(2);
}

void CorridorThrough(const std::string& name, const std::string& serve_args) {
  const fs::path d = TempDir("robot_" + name);
  Server server(d, "--world builtin:door " + serve_args);
  ASSERT_NE(server.log().find("camera mjpeg:"), std::string::npos) << server.log();
  const Result r =
      Shell(std::string(SV_CLI) + " robot run --connect " + server.Link() + " --camera " +
            server.Camera() + " --controller fusion --duration " + std::to_string(kRunS) +
            " --out " + (d / "rr").string() + " --json --log " + (d / "robot.mcap").string());
  const nlohmann::json truth = server.Finish();
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json run = nlohmann::json::parse(Slurp(d / "rr" / "run.json"));
  CheckLink(run);
  CheckTruth(run, truth);
  EXPECT_TRUE(fs::exists(d / "srv" / "trajectory.png"));
  EXPECT_TRUE(fs::exists(d / "rr" / "odometry.csv"));
  // The run's log, read by Foxglove's reader (CRCs on).
  const Result fox =
      Shell("node " + std::string(SV_MCAP_CHECK) + " " + (d / "robot.mcap").string(), 60);
  ASSERT_EQ(fox.code, 0) << fox.out;
  const nlohmann::json log = nlohmann::json::parse(fox.out);
  const int sips = run["link"]["sips"].get<int>();
  EXPECT_GE(log["channels"]["/robot/pose"]["messages"].get<int>(), static_cast<int>(8 * kRunS));
  EXPECT_GE(log["channels"]["/sonar/raw"]["messages"].get<int>(), sips);
  EXPECT_GT(log["channels"]["/camera/image"]["messages"].get<int>(), static_cast<int>(5 * kRunS));
  EXPECT_GT(log["channels"]["/fusion"]["messages"].get<int>(), static_cast<int>(5 * kRunS));
  EXPECT_GE(log["channels"]["/events"]["messages"].get<int>(), 3);  // connected, CONFIG, closed
  const std::string events = Slurp(d / "rr" / "events.log");
  EXPECT_NE(events.find("connected to sonarvision"), std::string::npos) << events;
  EXPECT_NE(events.find("closed"), std::string::npos) << events;
}

TEST(RobotRun, CorridorThroughTcp) { CorridorThrough("tcp", ""); }

TEST(RobotRun, CorridorThroughAPseudoTerminal) { CorridorThrough("pty", "--pty"); }

// The door-passing outcome, where it is exact: the same world and controller in virtual time
// pass the door without a touch, and a second run prints the same bytes.
TEST(RobotRun, TheFusionControllerPassesTheDoorInVirtualTime) {
  const fs::path d = TempDir("robot_virtual");
  const std::string cmd =
      "nav run --world builtin:door --controller fusion --max-time 42 --json --out " +
      (d / "nav").string();
  const Result a = RunCli(cmd);
  ASSERT_EQ(a.code, 0) << a.out;
  const nlohmann::json j = nlohmann::json::parse(a.out);
  EXPECT_TRUE(j["door_passed"].get<bool>()) << a.out;
  EXPECT_EQ(j["collisions"].get<int>(), 0) << a.out;
  EXPECT_EQ(RunCli(cmd).out, a.out);
}

TEST(RobotRun, AServerThatDiesIsAFaultAndTheRunIsKept) {
  const fs::path d = TempDir("robot_dies");
  Server server(d, "--world builtin:door");
  std::thread killer([&] {
    std::this_thread::sleep_for(3s);
    server.Kill();
  });
  const Result r = Shell(std::string(SV_CLI) + " robot run --connect " + server.Link() +
                         " --controller wander --duration 20 --out " + (d / "rr").string());
  killer.join();
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("error: tcp:127.0.0.1:"), std::string::npos) << r.out;
  const nlohmann::json run = nlohmann::json::parse(Slurp(d / "rr" / "run.json"));
  EXPECT_EQ(run["ended"], "fault");
  EXPECT_NE(run["fault"].get<std::string>().find("link failed"), std::string::npos) << run.dump(2);
  EXPECT_GT(run["link"]["sips"].get<int>(), 15);
  EXPECT_LT(run["duration_s"].get<double>(), 10.0);
  EXPECT_NE(Slurp(d / "rr" / "events.log").find("the robot is told to stop"), std::string::npos);
}

// A server that stalls mid-run (still connected, silent): the run stops commanding and ends
// within 2 s with one line naming the cause, keeps what it wrote, and exits 1; once the server
// resumes, a new run connects without restarting it.
TEST(RobotRun, AServerThatStallsIsAFaultWithinTwoSecondsAndTheRunIsKept) {
  const fs::path d = TempDir("robot_stalls");
  Server server(d, "--world builtin:door");
  std::chrono::steady_clock::time_point stalled_at;
  std::thread staller([&] {
    std::this_thread::sleep_for(3s);
    stalled_at = std::chrono::steady_clock::now();
    server.Signal(SIGSTOP);
  });
  const Result r = Shell(std::string(SV_CLI) + " robot run --connect " + server.Link() +
                         " --controller wander --duration 20 --out " + (d / "rr").string());
  const auto ended_at = std::chrono::steady_clock::now();
  staller.join();
  server.Signal(SIGCONT);
  const double latency_s = std::chrono::duration<double>(ended_at - stalled_at).count();
  std::cout << "stall to exit: " << latency_s << " s\n";
  EXPECT_LT(latency_s, 2.0);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("no SIP for 1."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(the robot is silent)"), std::string::npos) << r.out;
  const nlohmann::json run = nlohmann::json::parse(Slurp(d / "rr" / "run.json"));
  EXPECT_EQ(run["ended"], "fault");
  EXPECT_GT(run["link"]["sips"].get<int>(), 15);
  EXPECT_TRUE(fs::exists(d / "rr" / "odometry.csv"));
  EXPECT_NE(Slurp(d / "rr" / "events.log").find("the robot is told to stop"), std::string::npos);
  const Result again =
      Shell(std::string(SV_CLI) + " robot run --connect " + server.Link() +
            " --controller wander --duration 2 --json --out " + (d / "again").string());
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_GT(nlohmann::json::parse(Slurp(d / "again" / "run.json"))["link"]["sips"].get<int>(), 10);
}

TEST(RobotRun, TwoRobotsOnTwoPorts) {
  const fs::path d = TempDir("robot_two");
  const Result r =
      Shell(std::string(SV_CLI) +
            " sim serve --world builtin:office --robots 2 --port 0 --duration 6 --out " +
            (d / "srv").string() + " > " + (d / "serve.log").string() + " 2>&1 & sleep 1; cat " +
            (d / "serve.log").string());
  std::vector<std::string> ports;
  for (std::size_t at = 0; (at = r.out.find("127.0.0.1:", at)) != std::string::npos; at += 10)
    ports.push_back(r.out.substr(at, r.out.find('\n', at) - at));
  ASSERT_EQ(ports.size(), 2u) << r.out;
  const Result a =
      Shell(std::string(SV_CLI) + " robot run --connect tcp:" + ports[1] +
            " --controller wander --duration 2 --out " + (d / "rr").string() + " --json");
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_GT(nlohmann::json::parse(Slurp(d / "rr" / "run.json"))["link"]["sips"].get<int>(), 10);
}

TEST(RobotRun, BadLinksAreClearErrors) {
  const fs::path d = TempDir("robot_bad");
  Result r = Shell(std::string(SV_CLI) + " robot run --connect bogus:1 --out " + d.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected tcp:HOST:PORT or serial:/dev/PORT"), std::string::npos) << r.out;
  r = Shell(std::string(SV_CLI) + " robot run --connect tcp:127.0.0.1:1 --out " + d.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("tcp:127.0.0.1:1: cannot connect"), std::string::npos) << r.out;
  r = Shell(std::string(SV_CLI) + " robot run --connect serial:/dev/nonexistent-tty --out " +
            d.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/dev/nonexistent-tty"), std::string::npos) << r.out;
  r = Shell(std::string(SV_CLI) + " robot run --connect tcp:127.0.0.1:1 --controller nope --out " +
            d.string());
  EXPECT_EQ(r.code, 2) << r.out;
}

// A TCP peer on 127.0.0.1 that accepts one connection, sends `reply` (maybe nothing) and
// keeps the connection open until destroyed: not a robot.
class FakePeer {
 public:
  explicit FakePeer(std::string reply) : reply_(std::move(reply)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd_, 1) != 0 ||
        ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
      return;
    }
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] {
      client_ = ::accept(fd_, nullptr, nullptr);
      if (client_ >= 0 && !reply_.empty()) (void)::write(client_, reply_.data(), reply_.size());
    });
  }
  ~FakePeer() {
    ::shutdown(fd_, SHUT_RDWR);
    thread_.join();
    if (client_ >= 0) ::close(client_);
    ::close(fd_);
  }
  std::string Link() const { return "tcp:127.0.0.1:" + std::to_string(port_); }

 private:
  std::string reply_;
  int fd_ = -1, client_ = -1, port_ = 0;
  std::thread thread_;
};

TEST(RobotRun, APeerThatIsNotARobotIsAOneLineError) {
  const fs::path d = TempDir("robot_not_a_robot");
  const std::string garbage("hello\xfa\xfb\x03\x00\x00\x00\xff\xfe garbage", 22);
  for (const std::string& reply : {std::string(), garbage}) {
    FakePeer peer(reply);
    // The driver's warnings (one per attempt) are dropped; what is left is the exit code and
    // the error line.
    const Result r = Shell(std::string(SV_CLI) + " robot run --connect " + peer.Link() +
                           " --duration 1 --out " + d.string() + " > " + (d / "out").string() +
                           " 2>&1; echo \"exit $?\"; grep -v '^warn: ' " + (d / "out").string());
    EXPECT_EQ(r.out, "exit 2\nsonarvision: error: " + peer.Link() +
                         ": the robot did not complete the SYNC0/1/2 handshake in 6 attempts\n")
        << reply.size();
  }
}

}  // namespace
